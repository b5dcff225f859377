"""The README stays a two-minute read whose links, commands and example are true."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from tests.conftest import ROOT

README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").rglob("*.md"))
MAX_LINES = 200

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^```.*?^```", re.DOTALL | re.MULTILINE)
INLINE_CODE = re.compile(r"`[^`\n]*`")


def prose(text: str) -> str:
    """The text without code blocks and inline code, where brackets are not links."""
    return INLINE_CODE.sub("", FENCE.sub("", text))


def relative_links(path: Path) -> list[str]:
    """The link targets in a Markdown file that point into the checkout (no URL, no anchor-only)."""
    targets = (m.group(1) for m in LINK.finditer(prose(path.read_text(encoding="utf-8"))))
    return [t for t in targets if not re.match(r"^[a-z][a-z0-9+.-]*:", t) and not t.startswith("#")]


def table_commands(text: str) -> set[str]:
    """The subcommands named in the first column of a table: rows starting ``| `kb-agent NAME``."""
    return set(re.findall(r"^\| `kb-agent ([a-z][a-z-]*)", text, re.MULTILINE))


def cli_subcommands() -> set[str]:
    """The subcommands `kb-agent --help` lists, from the parser the CLI builds."""
    from kb_agent.cli import build_parser

    parser = build_parser([])
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return set(sub.choices)


def test_readme_is_at_most_200_lines():
    lines = len(README.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"README.md has {lines} lines; move detail to docs/ (at most {MAX_LINES})"


@pytest.mark.parametrize("path", [README, *DOCS], ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_to_files_that_exist(path):
    missing = [t for t in relative_links(path) if not (path.parent / t.split("#")[0]).exists()]
    assert not missing, f"{path.relative_to(ROOT)} links to files that do not exist: {missing}"


@pytest.mark.parametrize("path", [README, ROOT / "docs" / "cli.md"], ids=lambda p: p.name)
def test_every_subcommand_is_in_the_command_table(path):
    missing = cli_subcommands() - table_commands(path.read_text(encoding="utf-8"))
    assert not missing, f"{path.name}'s command table lacks kb-agent {', '.join(sorted(missing))}"


def test_every_bench_target_is_named_in_the_readme():
    from kb_agent.commands.bench import TARGETS

    row = next(line for line in README.read_text(encoding="utf-8").splitlines()
               if line.startswith("| `kb-agent bench"))
    missing = [t for t in TARGETS if f"`{t}`" not in row]
    assert not missing, f"README.md's bench row lacks {missing}"


def test_the_readme_example_is_the_shipped_example():
    """The README's KnowledgeBase code is examples/add_operator.py's, so running that checks it."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## The KnowledgeBase in 20 lines", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.DOTALL).group(1)
    example = (ROOT / "examples" / "add_operator.py").read_text(encoding="utf-8")
    assert code.strip() in example, "README.md's KnowledgeBase example differs from examples/add_operator.py"


def test_link_finder_sees_links_and_skips_code():
    text = "see [a](docs/a.md) and [web](https://x.org) `[no](b.md)`\n```\n[no](c.md)\n```\n[b](#top)"
    found = [m.group(1) for m in LINK.finditer(prose(text))]
    assert found == ["docs/a.md", "https://x.org", "#top"]
