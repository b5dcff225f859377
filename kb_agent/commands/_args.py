"""Shared CLI arguments and the option types that check them before any work starts.

Every numeric option is parsed by a type that says its range (``at_least(1)``,
``positive_float``, ``fraction``), so ``--budget -5`` is refused by argparse with one line,
before a run directory or any other file is written.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.agent.methods import LearningBudget
from kb_agent.errors import SourceError
from kb_agent.resources import NOVELTY_RULE, domain_dir


class DefaultsFormatter(argparse.HelpFormatter):
    """Help that ends each option's line with its default, unless the help says it already (or
    the option has none: not given is None, a flag's is off)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if (not action.option_strings or "default" in text or action.default is None
                or action.default is False or action.default == [] or action.default is argparse.SUPPRESS):
            return text
        return f"{text} (default: %(default)s)".lstrip()


class Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (and exit status 2): what was wrong, and where to
    look; its help shows every option's default."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", DefaultsFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} -h)\n")


def at_least(least: int):
    """An integer option of at least ``least``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"must be >= {least}, got {value}")
        return value
    parse.__name__ = f"integer >= {least}"
    return parse


def _number(text: str, fits, expected: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not fits(value):
        raise argparse.ArgumentTypeError(f"must be {expected}, got {text}")
    return value


def positive_float(text: str) -> float:
    """A number of seconds (or other amount) above zero."""
    return _number(text, lambda v: 0 < v < float("inf"), "a finite number > 0")


def fraction(text: str) -> float:
    """A share or probability in [0, 1]."""
    return _number(text, lambda v: 0.0 <= v <= 1.0, "in [0, 1]")


def novelty_argument(text: str) -> str:
    """A ``--novelty`` value: a name or a path (:data:`~kb_agent.resources.NOVELTY_RULE`), never
    empty (an empty one would be a stage with no novelty, the plain world again)."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected a novelty's name or the path of a .yaml file, got {text!r}")
    return text


def add_novelty_argument(parser: argparse.ArgumentParser, what: str, default: list[str] | None = None) -> None:
    """``--novelty``, repeatable, its help saying ``what`` it does and the rule that tells a
    name from a path."""
    parser.add_argument("--novelty", action="append", default=default, metavar="NAME", type=novelty_argument,
                        help=f"{what}; {NOVELTY_RULE}")


def add_domain_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain", help="a domain folder (domain.pddl + problem.pddl) or a domain file")
    parser.add_argument("problem", nargs="?", help="the problem file, when DOMAIN is a file")


def domain_files(args: argparse.Namespace) -> tuple[Path, Path]:
    domain = Path(args.domain)
    if not domain.exists() and not args.problem:
        domain = domain_dir(domain)  # a shipped domain's name
    if domain.is_dir():
        if args.problem:
            raise SourceError("give either a domain folder or a domain and a problem file", file=args.domain)
        return domain / "domain.pddl", domain / "problem.pddl"
    if not domain.exists():
        raise SourceError("no such file or folder", file=str(domain))
    if not args.problem:
        raise SourceError("a domain file needs a problem file after it", file=str(domain))
    return domain, Path(args.problem)


def add_budget_arguments(parser: argparse.ArgumentParser) -> None:
    """What a learning attempt may spend, and whether action models may close gaps."""
    defaults = LearningBudget()
    parser.add_argument("--budget", type=at_least(1), default=defaults.total_steps,
                        help=f"env steps per learning attempt (default {defaults.total_steps})")
    parser.add_argument("--episode-steps", type=at_least(1), default=defaults.episode_steps,
                        help=f"steps per learning episode (default {defaults.episode_steps})")
    parser.add_argument("--no-action-models", dest="action_models", action="store_false",
                        help="close gaps with RL executors only, as the paper does (default: the planner "
                             "also tries action models learned from every transition)")


def budget_of(args: argparse.Namespace) -> dict:
    """The LearningBudget fields those arguments give (for RunConfig.budget)."""
    return {"total_steps": args.budget, "episode_steps": args.episode_steps, "action_models": args.action_models}


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """How much a run prints as it goes (:func:`reporter_of` makes the reporter)."""
    parser.add_argument("--quiet", action="store_true", help="print stage summaries only (and warnings)")
    parser.add_argument("--full-plans", action="store_true",
                        help="print every plan in full (default: one line each, cut to the terminal)")


def reporter_of(args: argparse.Namespace):
    from kb_agent.agent import Reporter

    return Reporter(verbose=not args.quiet, full_plans=args.full_plans)


def add_engine_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--engine", default="enhsp",
                        help="UP planning engine: any one-shot planner UP has installed (default: enhsp)")


def add_planner_arguments(parser: argparse.ArgumentParser) -> None:
    add_engine_argument(parser)
    parser.add_argument("--timeout", type=positive_float, default=10.0,
                        help="time limit of the whole command in seconds, wall clock (default: 10): reading "
                             "the PDDL and every engine search (where one times out the engine's next search "
                             "gets what is left; ENHSP has 3); the planner's start, once per process, apart")
