"""`kb-agent check`: parse, round-trip and plan a domain, and say what is wrong if anything."""

from __future__ import annotations

import argparse

from kb_agent.commands._args import add_domain_arguments, add_planner_arguments, domain_files
from kb_agent.commands.plan import print_warnings
from kb_agent.pddl import read, round_trip
from kb_agent.planning import Planner
from kb_agent.planning.result import EXIT_STATUS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_domain_arguments(parser)
    add_planner_arguments(parser)


def run(args: argparse.Namespace) -> int:
    domain, problem = domain_files(args)
    kb = read(domain, problem)
    print(f"parsed   {domain} + {problem}: {len(kb.types)} types, {len(kb.entities)} entities, "
          f"{len(kb.predicates)} predicates, {len(kb.fluents)} fluents, {len(kb.operators)} operators")
    again = round_trip(kb)
    if again != kb:
        print(f"round trip FAILED: written and read back, the KB differs:\n{kb.diff(again)}")
        return 1
    print("round trip ok: read(write(kb)) == kb")
    result = Planner(args.engine, args.timeout).solve(kb)
    print_warnings(result)
    if not result.solved:
        print(f"planning {result.status.value}: {result.message}")
        return EXIT_STATUS[result.status]
    if kb.raw_sections:
        print(f"planned  {len(result.plan)} steps in {result.seconds:.2f} s "
              f"(not validated: the KB does not simulate {', '.join(s.keyword for s in kb.raw_sections)})")
        return 0
    if not kb.validate_plan(result.as_pairs()):
        final, failed = kb.simulate(result.as_pairs())
        where = f"step {failed + 1} {result.plan[failed]} is not applicable" if failed is not None else "the goal does not hold at the end"
        print(f"planned  {len(result.plan)} steps, but the plan does not validate: {where}")
        return 1
    print(f"planned  {len(result.plan)} steps in {result.seconds:.2f} s; the plan validates against the KB's own semantics")
    return 0
