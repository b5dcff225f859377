"""`kb-agent check`: parse, round-trip and plan a domain, and say what is wrong if anything.

Each step is a line on stdout as it ends; ``--json`` prints one JSON document instead, with
the same facts (``parsed``, ``round_trip``, ``planning``, ``validated``, ``fault``) and the
same exit status.
"""

from __future__ import annotations

import argparse
import json
import time

from kb_agent.commands._args import add_domain_arguments, add_planner_arguments, domain_files
from kb_agent.commands.plan import print_warnings
from kb_agent.pddl import read, round_trip
from kb_agent.planning import Planner
from kb_agent.planning.result import EXIT_STATUS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_domain_arguments(parser)
    add_planner_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print what was found as one JSON document")


def run(args: argparse.Namespace) -> int:
    facts: dict = {}
    status = check(args, facts, (lambda line: None) if args.json else print)
    if args.json:
        print(json.dumps(facts, indent=2))
    return status


def check(args: argparse.Namespace, facts: dict, say) -> int:
    """Check a domain step by step, each step's outcome put in ``facts`` and said as a line;
    the exit status. ``facts["fault"]`` is what is wrong, or None."""
    start = time.perf_counter()
    domain, problem = domain_files(args)
    kb = read(domain, problem)
    counts = {"types": len(kb.types), "entities": len(kb.entities), "predicates": len(kb.predicates),
              "fluents": len(kb.fluents), "operators": len(kb.operators)}
    facts.update(domain_file=str(domain), problem_file=str(problem), parsed=counts, round_trip=None, planning=None,
                 validated=None, fault=None)
    say(f"parsed   {domain} + {problem}: " + ", ".join(f"{n} {what}" for what, n in counts.items()))
    again = round_trip(kb)
    facts["round_trip"] = again == kb
    if again != kb:
        facts["fault"] = f"round trip: written and read back, the KB differs:\n{kb.diff(again)}"
        say(f"round trip FAILED: written and read back, the KB differs:\n{kb.diff(again)}")
        return 1
    say("round trip ok: read(write(kb)) == kb")
    result = Planner(args.engine, args.timeout, deadline=start + args.timeout).solve(kb)
    print_warnings(result)
    facts["planning"] = {"status": result.status.value, "length": len(result.plan) if result.solved else None,
                         "seconds": round(result.seconds, 3), "engine": result.engine, "message": result.message,
                         "warnings": list(result.warnings)}
    if not result.solved:
        facts["fault"] = f"planning {result.status.value}: {result.message}"
        say(facts["fault"])
        return EXIT_STATUS[result.status]
    if kb.raw_sections:
        unsimulated = ", ".join(s.keyword for s in kb.raw_sections)
        say(f"planned  {len(result.plan)} steps in {result.seconds:.2f} s (not validated: the KB does not simulate "
            f"{unsimulated})")
        return 0
    facts["validated"] = kb.validate_plan(result.as_pairs())
    if not facts["validated"]:
        final, failed = kb.simulate(result.as_pairs())
        where = f"step {failed + 1} {result.plan[failed]} is not applicable" if failed is not None else "the goal does not hold at the end"
        facts["fault"] = f"the plan does not validate: {where}"
        say(f"planned  {len(result.plan)} steps, but the plan does not validate: {where}")
        return 1
    say(f"planned  {len(result.plan)} steps in {result.seconds:.2f} s; the plan validates against the KB's own semantics")
    return 0
