"""Generic code states contracts: no shipped novelty, entity, item, action or state is named in
``kb_agent/`` code, comments or docstrings, and no particular seed's result is quoted there
(issue 33). The names are read from the data files under ``kb_agent/data``; the evidence for a
choice lives in docs/decisions/evidence.md."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from tests.conftest import ROOT

PACKAGE = ROOT / "kb_agent"
DATA = PACKAGE / "data"

# Shipped names that are also plain English or code words: a name maps to a pattern of the
# colliding use of any of its forms (an occurrence inside a match of it is allowed; None:
# every occurrence) and why.
ALLOWED: dict[str, tuple[str | None, str]] = {
    "seed": (None, "the random seed every run takes (kb_agent/seeds.py)"),
    "key": (None, "a mapping's or a sort's key"),
    "log": (None, "the transition log (agent/action_models/log.py), logging, a log scale"),
    "strip": (None, "str.strip; a strip of frames; PDDL's :strips"),
    "jar": (None, "the planner's Java archive"),
    "shape": (None, "an array's shape"),
    "pick": (None, "plain English: to choose"),
    "axe": (r"\baxes\b", "the plural of axis (an array's, a plot's)"),
    "saw": (None, "plain English: the past tense of see"),
    "well": (None, "plain English: as well, well before"),
    "kernel": (None, "the operating system's kernel, a fused GPU kernel"),
    "gather": (None, "plain English: to collect; torch.gather"),
    "hot": (r"one-hot", "a one-hot encoding"),
    "fold": (r'overflow="fold"', "rich's overflow mode"),
    "dry": (r"dry-run", "the --dry-run option"),
    "interact": (r"\binteract\b(?=\(|, | import|$)", "world/play.py's interactive loop, interact()"),
    "break": (r"(^|:)\s*break\s*(#.*)?$|\bbreaks\b", "the Python statement; plain English: a plan breaks"),
    "fire": (r"\bfire\(|`fire`|\bfires\b", "a world rule fires (Rule.fire, world/rules.py)"),
    "wall": (r"\bwall[- ](clock|time)\b|\bwall: seconds|\"wall\"\)|border: str = \"wall\"",
             "wall-clock time; the world format's documented default border type (domains/README.md)"),
    "air": (r'(free|nothing): str = "air"',
            "the world and agent formats' documented default free space (domains/README.md)"),
    "door": (r"rooms\.door\b|^\s*door: str", "the world format's field map.rooms.door (world/spec.py)"),
}

# a particular seed's result ("seed 3 took", "on seeds 0-4"), not a range of run seeds ("seeds 0 .. N-1")
SEED_RESULT = re.compile(r"\bseeds? \d+(?!\s*\.\.)")


def shipped_names() -> dict[str, str]:
    """Every shipped novelty (file stem) and every name a world or novelty file gives an entity,
    item, action or state, each with the file it comes from."""
    names: dict[str, str] = {}
    novelties = sorted(DATA.glob("novelties/*.yaml")) + sorted(DATA.glob("domains/*/novelties/*.yaml"))
    for path in novelties:
        names.setdefault(path.stem, str(path.relative_to(ROOT)))
    for path in sorted(DATA.glob("domains/*/world.yaml")) + novelties:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        for field in ("entities", "items", "actions", "states"):
            for name in data.get(field) or ():
                names.setdefault(str(name), str(path.relative_to(ROOT)))
    return names


def word_forms(names: dict[str, str]) -> dict[str, str]:
    """The whole words that name a shipped thing: the name, its plural, and with spaces for
    underscores (``pogo stick``), each mapped to the name."""
    forms: dict[str, str] = {}
    for name in names:
        spaced = name.replace("_", " ")
        for form in {name, name + "s", spaced, spaced + "s"}:
            forms.setdefault(form, name)
    return forms


WORD = re.compile(r"[A-Za-z0-9_]+")


def mentions(line: str, forms: dict[str, str], longest: int):
    """(form, start, end) of each shipped name in ``line``: a whole word, words one space apart
    (``pogo stick``; up to ``longest`` spaces), or a compound name inside a longer identifier
    (``x_tree_log_1``)."""
    tokens = [(m.group(), m.start(), m.end()) for m in WORD.finditer(line)]
    for i, (word, start, end) in enumerate(tokens):
        phrase, stop = word, end
        for following, begins, ends in tokens[i + 1:i + 1 + longest]:
            if begins != stop + 1 or line[stop] != " ":
                break
            phrase, stop = f"{phrase} {following}", ends
            if phrase in forms:
                yield phrase, start, stop
        if word in forms:
            yield word, start, end
            continue
        parts, offsets = word.split("_"), [start]
        for part in parts:
            offsets.append(offsets[-1] + len(part) + 1)
        for a in range(len(parts)):
            for b in range(a + 2, len(parts) + 1):
                if "_".join(parts[a:b]) in forms:
                    yield "_".join(parts[a:b]), offsets[a], offsets[b] - 1


def offences(label: str, text: str, forms: dict[str, str]) -> list[str]:
    """``label:line: ...`` for every shipped name (outside ALLOWED's uses) and every seed's
    result in ``text``."""
    found, longest = [], max(form.count(" ") for form in forms)
    for number, line in enumerate(text.splitlines(), 1):
        for word, start, end in mentions(line, forms, longest):
            if forms[word] in ALLOWED:
                pattern = ALLOWED[forms[word]][0]
                if pattern is None or any(m.start() <= start and end <= m.end() for m in re.finditer(pattern, line)):
                    continue
            found.append(f"{label}:{number}: {word!r} names {forms[word]!r}: {line.strip()}")
        found += [f"{label}:{number}: a seed's result: {line.strip()}" for _ in SEED_RESULT.finditer(line)]
    return found


def sources() -> list[Path]:
    """The package's Python files, data left out."""
    return [path for path in sorted(PACKAGE.rglob("*.py"))
            if DATA not in path.parents]


@pytest.fixture(scope="module")
def forms() -> dict[str, str]:
    return word_forms(shipped_names())


def test_names_come_from_the_data_files(forms):
    names = shipped_names()
    assert any("/domains/" in where and "/novelties/" in where for where in names.values())
    assert any(where.endswith("world.yaml") for where in names.values())
    assert all(form in forms for form in names)


def test_the_scan_catches_a_novelty_an_entity_and_a_seed(forms):
    """The check itself: a shipped novelty and entity in a comment, and a seed's result, fail."""
    novelty = next(iter(sorted(DATA.glob("novelties/*.yaml")))).stem
    world = yaml.safe_load(next(iter(sorted(DATA.glob("domains/*/world.yaml")))).read_text(encoding="utf-8"))
    entity = next(e for e in world["entities"] if e not in ALLOWED)
    compound = next(name for name in shipped_names() if "_" in name)
    text = (f"x = 1  # as {novelty} showed\n# facing a {entity}\n# seed 3 took 2,000 steps\nbreak\n"
            f"# e.g. learned_{compound}_1\n")
    assert [line.split(":")[1] for line in offences("f.py", text, forms)] == ["1", "2", "3", "5"]


def test_every_allowed_word_is_a_shipped_name():
    """An allow-list entry that no longer collides is dropped, not kept as a loophole."""
    assert sorted(set(ALLOWED) - set(shipped_names())) == []


def test_generic_code_names_no_novelty_entity_or_seed(forms):
    found = [line for path in sources()
             for line in offences(str(path.relative_to(ROOT)), path.read_text(encoding="utf-8"), forms)]
    if found:
        pytest.fail("\n".join([f"{len(found)} lines name a shipped thing (state the contract; the "
                                "evidence goes to docs/decisions/evidence.md):", *found]), pytrace=False)
