"""`kb-agent demo`: the main job on the built-in pogostick domain."""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.commands.plan import print_result
from kb_agent.pddl import read_dir
from kb_agent.planning import Planner

POGOSTICK = Path(__file__).resolve().parents[2] / "domains" / "pogostick"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--domain", default=str(POGOSTICK), help="domain folder (default: pogostick)")


def run(args: argparse.Namespace) -> int:
    kb = read_dir(args.domain)
    print(f"{kb}\nplanning {kb.problem} with ENHSP ...")
    result = Planner().solve(kb)
    print_result(result)
    if result.solved:
        print("plan validates against the KB's own semantics:", kb.validate_plan(result.as_pairs()))
    return 0 if result.solved else 1
