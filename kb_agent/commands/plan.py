"""`kb-agent plan`: plan a domain's problem and print the plan."""

from __future__ import annotations

import argparse
import sys

from kb_agent.commands._args import add_domain_arguments, add_planner_arguments, domain_files
from kb_agent.pddl import read
from kb_agent.planning import Planner
from kb_agent.planning.result import EXIT_STATUS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_domain_arguments(parser)
    add_planner_arguments(parser)


def print_warnings(result) -> None:
    """Each of the result's warnings on one line of stderr, so stdout stays the plan."""
    for warning in result.warnings:
        print(f"warning: {warning}", file=sys.stderr)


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
    print_warnings(result)
    print_result(result)
    return EXIT_STATUS[result.status]
