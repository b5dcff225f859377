"""The `kb-agent` command line: one subcommand per job, each implemented in its own module.

Subcommands are registered by dotted path and imported only when used, so `kb-agent plan`
does not pay for torch and `kb-agent play` does not pay for the planner.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from kb_agent.errors import KBAgentError

# name -> (module with `add_arguments(parser)` and `run(args) -> int`, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "plan": ("kb_agent.commands.plan", "plan a domain's problem and print the plan"),
    "check": ("kb_agent.commands.check", "parse, round-trip and plan a domain; say what is wrong"),
    "play": ("kb_agent.commands.play", "step through a world by typing action names"),
    "bench": ("kb_agent.commands.bench", "measure speed and sample efficiency"),
    "run": ("kb_agent.commands.run", "run the agent on a domain through a curriculum of novelties"),
    "demo": ("kb_agent.commands.demo", "a short novelty curriculum on the pogostick domain"),
    "inspect": ("kb_agent.commands.inspect", "how a KB grew: operators, provenance, slots, diffs"),
    "report": ("kb_agent.commands.report", "an HTML report with plots for one or several runs"),
}


def build_parser(argv: list[str]) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="kb-agent", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        sub_parser = sub.add_parser(name, help=help_text, description=help_text)
        sub_parser.set_defaults(_module=module)
        if argv[:1] == [name]:  # only the chosen command's module is imported
            importlib.import_module(module).add_arguments(sub_parser)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser(argv).parse_args(argv)
    try:
        return int(importlib.import_module(args._module).run(args) or 0)
    except KBAgentError as err:
        print(f"kb-agent: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("kb-agent: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
