"""`kb-agent bench planner`: one problem, planned cold (a JVM per call) and by kb-agent's planner.

On the same domain.pddl and problem.pddl, in one run: ENHSP started as a user would start it
(``java -jar enhsp.jar``, a JVM per call), kb-agent's planner with each backend and the
engine actually running (a fresh plan cache per call, so no answer comes from a cache), and
a cached answer. The first call of a backend (its worker and JVM starting) is shown apart
from the median of the calls after it.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from kb_agent.commands._args import at_least
from kb_agent.commands.bench._json import add_json_argument, print_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain", nargs="?", default="pogostick",
                        help="a folder with domain.pddl and problem.pddl (a shipped name, or a run's "
                             "knowledge/NN_stage folder); default: pogostick")
    parser.add_argument("--repeats", type=at_least(1), default=5, help="timed calls of each kind (default: 5)")
    parser.add_argument("--engine", default="enhsp", help="UP engine name (default: enhsp)")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.pddl import read_dir
    from kb_agent.planning import PlanCache, Planner
    from kb_agent.planning.engines import profile
    from kb_agent.resources import domain_dir

    folder = domain_dir(args.domain)
    kb = read_dir(folder)
    search = profile(args.engine).searches[0]
    rows: dict[str, dict] = {}
    if args.engine == "enhsp":
        rows["java -jar enhsp.jar (cold)"] = _timed(args.repeats, lambda: _cold(folder, search), first=False)
    for backend in ("up", "warm"):
        def call(backend=backend):
            result = Planner(args.engine, timeout=60, cache=PlanCache(), backend=backend).solve(kb)
            if not result.solved:
                raise SystemExit(f"{backend}: {result.status.value}: {result.message}")
            return len(result.plan)
        rows[f"kb-agent planner, {backend} backend"] = _timed(args.repeats, call, first=True)
    planner = Planner(args.engine, timeout=60)
    planner.solve(kb)
    rows["kb-agent planner, cached"] = _timed(max(args.repeats, 100), lambda: len(planner.solve(kb).plan), first=False)
    _show(folder, search, rows, args.json)
    return 0


def _cold(folder: Path, search: str) -> int:
    """ENHSP on the folder's files in a JVM of its own; the plan's length."""
    from kb_agent.planning.engines import enhsp_jar

    with tempfile.TemporaryDirectory() as tmp:
        plan = Path(tmp) / "plan.txt"
        subprocess.run(["java", "-jar", enhsp_jar(), "-o", str(folder / "domain.pddl"), "-f", str(folder / "problem.pddl"),
                        "-sp", str(plan), "-npm", *search.split()], capture_output=True, check=True, timeout=300)
        return sum(1 for line in plan.read_text().splitlines() if line.startswith("("))


def _timed(repeats: int, call, first: bool) -> dict:
    """Seconds of ``repeats`` calls (after one untimed-apart first call when ``first``)."""
    opening = None
    if first:
        start = time.perf_counter()
        call()
        opening = time.perf_counter() - start
    seconds, length = [], 0
    for _ in range(repeats):
        start = time.perf_counter()
        length = call()
        seconds.append(time.perf_counter() - start)
    return {"first": opening, "median": statistics.median(seconds), "min": min(seconds), "max": max(seconds),
            "calls": repeats, "plan_length": length}


def _show(folder: Path, search: str, rows: dict[str, dict], as_json: bool) -> None:
    cold = next((r["median"] for name, r in rows.items() if "cold" in name), None)
    for row in rows.values():
        row["speedup_vs_cold"] = cold / row["median"] if cold else None
    if as_json:
        print_json({"problem": str(folder), "search": search, "rows": rows})
        return
    print(f"{folder}: {search or 'default search'}, median of {next(iter(rows.values()))['calls']} calls each")
    print(f"  {'how':38} {'first':>8} {'median':>8} {'min':>8} {'max':>8} {'vs cold':>8}  plan")
    for name, r in rows.items():
        first = f"{r['first']:.3f}" if r["first"] is not None else "-"
        ratio = f"{r['speedup_vs_cold']:.1f}x" if r["speedup_vs_cold"] else "-"
        print(f"  {name:38} {first:>8} {r['median']:8.3f} {r['min']:8.3f} {r['max']:8.3f} {ratio:>8}  "
              f"{r['plan_length']} steps")
