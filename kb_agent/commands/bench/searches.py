"""`kb-agent bench searches DIR`: each search of an engine's portfolio on a corpus of problems,
and what every order of the portfolio would have cost on it.

The problems are the folders under DIR (DIR itself included) holding both ``domain.pddl``
and ``problem.pddl``: a directory recorded with $KB_AGENT_RECORD_PROBLEMS
(:mod:`kb_agent.planning.recording`) or a run's ``knowledge/``. Each search of the engine's
profile runs once on each problem with the timeout, on the backend the planner would use
(the warm JVM for ENHSP), after one untimed solve that pays the worker's and JVM's start;
after a search that timed out or failed (the worker then starts again) an untimed solve of
a one-action problem waits the new start out, so no search is charged for another's kill.

An order's cost is what the planner's portfolio (:class:`kb_agent.planning.Planner`) would
have spent: per problem, the times of its searches in that order up to the first that
solves, proves no plan (an incomplete search's "no plan" is not believed: the next search
runs) or fails. A problem no search of the order answers is *unanswered*; the planner would
then go on to its patience, which the simulation leaves out.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import sys
import time
from pathlib import Path

from kb_agent.commands._args import add_engine_argument, at_least, positive_float
from kb_agent.commands.bench._json import print_json

OUTCOMES = ("solved", "unsolvable", "timeout", "error")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("directory", metavar="DIR",
                        help="where the problems are: every folder under it (itself included) with both "
                             "domain.pddl and problem.pddl, e.g. a $KB_AGENT_RECORD_PROBLEMS directory or a "
                             "run's knowledge/")
    add_engine_argument(parser)
    parser.add_argument("--timeout", type=positive_float, default=10.0,
                        help="wall-clock seconds per search and problem (default: 10)")
    parser.add_argument("--limit", type=at_least(1), help="only the first N problems, by folder path")
    parser.add_argument("--json", action="store_true", help="print every measurement as JSON")


def run(args: argparse.Namespace) -> int:
    from kb_agent.planning.backends import backend_for
    from kb_agent.planning.engines import java_problem, profile
    from kb_agent.planning.result import EXIT_STATUS, PlanStatus

    root = Path(args.directory)
    folders = problem_folders(root)[:args.limit]
    engine = profile(args.engine)
    missing = java_problem() if engine.needs_java else None
    if missing:
        print(f"kb-agent: {missing}", file=sys.stderr)
        return EXIT_STATUS[PlanStatus.UNAVAILABLE]
    backend = backend_for(args.engine)
    texts = [((f / "domain.pddl").read_text(), (f / "problem.pddl").read_text()) for f in folders]
    backend.solve(*texts[0], args.engine, args.timeout, engine.searches[0])  # untimed: the start, JIT warming
    _ready(backend, args, engine.searches[0])
    problems = [{"folder": str(folder), "runs": {s: _timed(backend, d, p, args, s) for s in engine.searches}}
                for folder, (d, p) in zip(folders, texts)]
    report = {"directory": str(root), "engine": args.engine, "backend": backend.name, "timeout": args.timeout,
              "searches": list(engine.searches), "incomplete": sorted(engine.incomplete),
              "summary": {s: summary([p["runs"][s] for p in problems]) for s in engine.searches},
              "orders": orders(problems, engine.searches, engine.incomplete), "problems": problems}
    if args.json:
        print_json(report)
    else:
        print("\n".join(table(report)))
    return 0


def problem_folders(root: Path) -> list[Path]:
    """The folders under ``root`` (itself included) with both files, sorted by path; a
    KBAgentError where ``root`` is no folder or holds no such pair."""
    from kb_agent.errors import SourceError

    if not root.is_dir():
        raise SourceError("no such folder", file=str(root))
    found = sorted(p.parent for p in root.rglob("problem.pddl") if (p.parent / "domain.pddl").is_file())
    if not found:
        raise SourceError("no folder here or below holds both domain.pddl and problem.pddl", file=str(root))
    return found


def _timed(backend, domain: str, problem: str, args: argparse.Namespace, search: str) -> dict:
    """One search on one problem: its outcome, seconds of wall clock and plan length."""
    from kb_agent.planning.result import PlanStatus
    from kb_agent.planning.up_bridge import PRUNED

    start = time.perf_counter()
    status, steps, message = backend.solve(domain, problem, args.engine, args.timeout, search)
    seconds = time.perf_counter() - start
    if status is PlanStatus.TIMEOUT and message.endswith(PRUNED):
        outcome = "unsolvable"  # told as a timeout by the planner's bridge: not believed
    else:
        outcome = status.value if status.value in OUTCOMES else "error"
    if outcome in ("timeout", "error"):  # the worker was killed, or died
        _ready(backend, args, search)
    return {"outcome": outcome, "seconds": seconds, "plan_length": len(steps) if outcome == "solved" else None,
            "message": message}


def _ready(backend, args: argparse.Namespace, search: str) -> None:
    """Wait, untimed, until the backend's worker (started again after a kill) answers."""
    from kb_agent.planning.jvm import TINY_DOMAIN, TINY_PROBLEM

    backend.solve(TINY_DOMAIN, TINY_PROBLEM, args.engine, args.timeout, search)


def summary(runs: list[dict]) -> dict:
    """One search over the corpus: outcomes counted, seconds (total, median, p90, max), mean
    plan length of the problems it solved."""
    from kb_agent.experiments.suite import nearest_rank

    seconds = sorted(r["seconds"] for r in runs)
    lengths = [r["plan_length"] for r in runs if r["outcome"] == "solved"]
    return {**{o: sum(r["outcome"] == o for r in runs) for o in OUTCOMES},
            "total": sum(seconds), "median": statistics.median(seconds),
            "p90": nearest_rank(seconds, 0.9), "max": seconds[-1],
            "mean_plan_length": statistics.mean(lengths) if lengths else None}


def orders(problems: list[dict], searches: tuple[str, ...], incomplete: frozenset[str]) -> list[dict]:
    """Every order of the searches with its simulated portfolio cost, cheapest first (fewest
    unanswered, then fewest seconds); ``current`` marks the profile's own order."""
    found = []
    for order in itertools.permutations(searches):
        seconds, unanswered = 0.0, 0
        for problem in problems:
            for search in order:
                run = problem["runs"][search]
                seconds += run["seconds"]
                answered = run["outcome"] == "solved" or (run["outcome"] == "unsolvable" and search not in incomplete)
                if answered or run["outcome"] == "error":  # the planner's portfolio stops at an error too
                    unanswered += not answered
                    break
            else:
                unanswered += 1
        found.append({"order": list(order), "seconds": seconds, "unanswered": unanswered,
                      "current": order == tuple(searches)})
    return sorted(found, key=lambda o: (o["unanswered"], o["seconds"]))


def table(report: dict) -> list[str]:
    """The report as plain text lines of at most 100 columns (a long DIR's line apart)."""
    searches, incomplete = report["searches"], set(report["incomplete"])
    prefix, label = _labels(searches)
    count = sum(report["summary"][searches[0]][o] for o in OUTCOMES)
    searches_are = f" (its searches: {prefix} NAME)" if prefix else ""
    lines = [f"{count} problems under {report['directory']}",
             f"engine {report['engine']}{searches_are}, {report['backend']} backend, "
             f"{report['timeout']:g} s timeout per search and problem",
             f"  {'search':22}{'solved':>7}{'unsolv.':>8}{'timeout':>8}{'error':>6}"
             f"{'total s':>9}{'median':>8}{'p90':>8}{'max':>8}{'mean plan':>10}"]
    for search in searches:
        s = report["summary"][search]
        mean = f"{s['mean_plan_length']:.1f}" if s["mean_plan_length"] is not None else "-"
        name = label[search] + (" *" if search in incomplete else "")
        lines.append(f"  {name:22}{s['solved']:7d}{s['unsolvable']:8d}{s['timeout']:8d}{s['error']:6d}"
                     f"{s['total']:9.2f}{s['median']:8.3f}{s['p90']:8.3f}{s['max']:8.3f}{mean:>10}")
    if incomplete:
        lines.append("  * incomplete: its \"unsolvable\" is not believed, the portfolio goes on to the next search")
    lines += ["", "portfolio orders, each problem's searches tried in turn until one solves, proves no plan or fails:",
              f"  {'order':58}{'total s':>9}{'unanswered':>12}"]
    for o in report["orders"]:
        order = " > ".join(label[s] for s in o["order"])
        lines.append(f"  {order:58}{o['seconds']:9.2f}{o['unanswered']:12d}" + ("  current" if o["current"] else ""))
    return lines


def _labels(searches: list[str]) -> tuple[str, dict[str, str]]:
    """The words every search begins with, and each search's name as shown: without them
    ("" shown as "default")."""
    words = [s.split() for s in searches]
    shared = 0
    while len(searches) > 1 and all(len(w) > shared + 1 and w[shared] == words[0][shared] for w in words):
        shared += 1
    return " ".join(words[0][:shared]), {s: " ".join(w[shared:]) or "default" for s, w in zip(searches, words)}
