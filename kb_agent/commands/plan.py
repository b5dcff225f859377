"""`kb-agent plan`: plan a domain's problem and print the plan."""

from __future__ import annotations

import argparse

from kb_agent.commands._domain_args import add_domain_arguments, add_planner_arguments, domain_files
from kb_agent.pddl import read
from kb_agent.planning import PlanStatus, Planner

EXIT = {PlanStatus.SOLVED: 0, PlanStatus.UNSOLVABLE: 1, PlanStatus.TIMEOUT: 1,
        PlanStatus.UNAVAILABLE: 3, PlanStatus.UNSUPPORTED: 2, PlanStatus.ERROR: 1}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_domain_arguments(parser)
    add_planner_arguments(parser)


def print_result(result) -> None:
    if result.solved:
        for i, step in enumerate(result.plan, start=1):
            print(f"{i:3d}. {step}")
        print(f"plan length {len(result.plan)}, planning time {result.seconds:.2f} s"
              + (" (cached)" if result.cached else "") + f", engine {result.engine}")
    else:
        print(f"{result.status.value}: {result.message}")


def run(args: argparse.Namespace) -> int:
    kb = read(*domain_files(args))
    result = Planner(args.engine, args.timeout).solve(kb)
    print_result(result)
    return EXIT[result.status]
