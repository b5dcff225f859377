"""`kb-agent plan`: plan a domain's problem and print the plan.

The plan goes to stdout (or to ``--out FILE``) in the IPC plan format, one ``(operator args)``
a line and a ``; cost`` comment, as VAL and other planners' tools read it; the outcome
(length and time, or why there is no plan) and warnings go to stderr. ``--json`` prints one
JSON document on stdout instead (:func:`as_json`); the exit status is the same.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from kb_agent.commands._args import add_domain_arguments, add_planner_arguments, domain_files
from kb_agent.files import write_text
from kb_agent.pddl import read
from kb_agent.planning import Planner
from kb_agent.planning.result import EXIT_STATUS, PlanStatus

def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_domain_arguments(parser)
    add_planner_arguments(parser)
    parser.add_argument("--out", metavar="FILE", help="write the plan to FILE (IPC plan format) instead of stdout; "
                                                      "nothing is written when there is no plan")
    parser.add_argument("--json", action="store_true", help="print the outcome and the plan as one JSON document")


def print_warnings(result) -> None:
    """Each of the result's warnings on one line of stderr, so stdout stays the plan."""
    for warning in result.warnings:
        print(f"warning: {warning}", file=sys.stderr)


def plan_text(result) -> str:
    """A solved result's plan in the IPC plan format: one step a line, then its cost."""
    return "".join(f"{step}\n" for step in result.plan) + f"; cost = {len(result.plan)} (unit cost)\n"


def outcome(result, planner: Planner) -> str:
    """The one line saying how planning ended (for a timeout: how many searches were made,
    all within ``--timeout``, and their time in all)."""
    if result.solved:
        return (f"plan length {len(result.plan)}, planning time {result.seconds:.2f} s"
                + (" (cached)" if result.cached else "") + f", engine {result.engine}")
    searches = (f" ({planner.engine_runs} searches, {planner.seconds:.2f} s in all)"
                if result.status is PlanStatus.TIMEOUT and planner.engine_runs > 1 else "")
    return f"{result.status.value}: {result.message}{searches}"


def as_json(result, kb) -> dict:
    """A result as ``--json`` prints it: status, the plan's steps as text, its length and cost
    (unit cost; None where the task has a metric of its own, which is not computed, or no plan
    was found), planning seconds, engine, message and warnings."""
    length = len(result.plan) if result.solved else None
    return {"status": result.status.value, "plan": [str(step) for step in result.plan], "length": length,
            "cost": length if kb.task.metric is None else None, "seconds": round(result.seconds, 3),
            "engine": result.engine, "message": result.message, "warnings": list(result.warnings)}


def run(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    kb = read(*domain_files(args))
    planner = Planner(args.engine, args.timeout, deadline=start + args.timeout)
    result = planner.solve(kb)
    print_warnings(result)
    if result.solved and args.out:
        write_text(args.out, plan_text(result))
    if args.json:
        print(json.dumps(as_json(result, kb), indent=2))
        return EXIT_STATUS[result.status]
    if result.solved and not args.out:
        sys.stdout.write(plan_text(result))  # a reader gone (``| head -1``) ends quietly: see cli.main
        sys.stdout.flush()
    print(outcome(result, planner), file=sys.stderr)
    return EXIT_STATUS[result.status]
