"""Shared CLI arguments: a domain folder, or explicit domain and problem files."""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.agent.methods import LearningBudget
from kb_agent.errors import SourceError
from kb_agent.resources import domain_dir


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
    parser.add_argument("--budget", type=int, default=defaults.total_steps,
                        help=f"env steps per learning attempt (default {defaults.total_steps})")
    parser.add_argument("--episode-steps", type=int, default=defaults.episode_steps,
                        help=f"steps per learning episode (default {defaults.episode_steps})")
    parser.add_argument("--no-action-models", dest="action_models", action="store_false",
                        help="close gaps with RL executors only, as the paper does (default: the planner "
                             "also tries action models learned from every transition)")


def budget_of(args: argparse.Namespace) -> dict:
    """The LearningBudget fields those arguments give (for RunConfig.budget)."""
    return {"total_steps": args.budget, "episode_steps": args.episode_steps, "action_models": args.action_models}


def add_planner_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--engine", default="enhsp", help="UP planning engine (default: enhsp)")
    parser.add_argument("--timeout", type=float, default=10.0, help="planner timeout in seconds (default: 10)")
