"""The `kb-agent` command line: one subcommand per job, each implemented in its own module.

Subcommands are registered by dotted path and imported only when used, so `kb-agent plan`
does not pay for torch and `kb-agent play` does not pay for the planner.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import signal
import sys
import threading

import kb_agent
from kb_agent.commands._args import Parser
from kb_agent.errors import describe

# name -> (module with `add_arguments(parser)` and `run(args) -> int`, one-line help)
COMMANDS: dict[str, tuple[str, str]] = {
    "list": ("kb_agent.commands.list", "the shipped domains and novelties, and the methods"),
    "plan": ("kb_agent.commands.plan", "plan a domain's problem and print the plan"),
    "check": ("kb_agent.commands.check", "parse, round-trip and plan a domain; say what is wrong"),
    "play": ("kb_agent.commands.play", "step through a world by typing action names"),
    "bench": ("kb_agent.commands.bench", "measure speed and sample efficiency"),
    "run": ("kb_agent.commands.run", "run the agent on a domain through a curriculum of novelties"),
    "sweep": ("kb_agent.commands.sweep", "a grid of methods x seeds x curricula, in parallel (local or Ray)"),
    "demo": ("kb_agent.commands.demo", "a short novelty curriculum on the pogostick domain"),
    "inspect": ("kb_agent.commands.inspect", "how a KB grew: operators, provenance, slots, diffs"),
    "report": ("kb_agent.commands.report", "an HTML report with plots for one or several runs"),
}


class _Version(argparse.Action):
    """``--version``, asked only when given (the commit takes three git calls)."""

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"kb-agent {kb_agent.version()}")
        parser.exit()


def build_parser(argv: list[str]) -> argparse.ArgumentParser:
    parser = Parser(prog="kb-agent", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action=_Version, nargs=0, help="show the version (and git commit) and exit")
    parser.add_argument("--debug", action="store_true", help="show the traceback of any error")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        sub_parser = sub.add_parser(name, help=help_text, description=help_text)
        sub_parser.set_defaults(_module=module)
        if [a for a in argv if a != "--debug"][:1] == [name]:  # only the chosen command's module is imported
            importlib.import_module(module).add_arguments(sub_parser)
    return parser


class Terminated(BaseException):
    """SIGTERM, raised where the process is, so that what runs unwinds as on an interrupt: the
    planner worker and its JVM are stopped and a half-written stage is left out, not kept."""


@contextlib.contextmanager
def _terminate_as_exception():
    if threading.current_thread() is not threading.main_thread():
        yield  # a signal handler can only be set from the main thread
        return

    def terminate(signum, frame):
        raise Terminated

    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: list[str] | None = None) -> int:
    """Run one command. Exit status: 0 done, 1 the goal was not reached (a run whose last
    stage failed, an unsolvable problem), 2 bad input (a file, an option), 3-6 the planner's
    other outcomes (see kb_agent.planning.result), 70 an internal error, 130 interrupted; a
    reader that stopped reading (``kb-agent list | head -1``) ends it quietly with 0.
    Every error is one line on stderr; ``--debug`` shows the traceback."""
    argv = sys.argv[1:] if argv is None else argv
    debug = "--debug" in argv
    args = build_parser(argv).parse_args(argv)
    try:
        with _terminate_as_exception():
            status = int(importlib.import_module(args._module).run(args) or 0)
            sys.stdout.flush()  # a reader gone shows here, not in the interpreter's flush at exit
            return status
    except BrokenPipeError:  # as the Python docs recommend (signal module, "Note on SIGPIPE")
        _drop_stdout()
        return 0
    except KeyboardInterrupt:
        print("kb-agent: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print("kb-agent: terminated", file=sys.stderr)
        return 128 + signal.SIGTERM
    except Exception as err:  # the boundary: every failure becomes one line
        if debug:
            raise
        code, message = describe(err)
        print(f"kb-agent: {message}", file=sys.stderr)
        return code


def _drop_stdout() -> None:
    """Point stdout at the null device, so that what is left in its buffer is flushed there at
    exit, not to the closed pipe (which would print a traceback and exit 120)."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (AttributeError, OSError, ValueError):
        pass  # a stdout with no file descriptor (a test's capture) has nothing to flush at exit


if __name__ == "__main__":
    sys.exit(main())
