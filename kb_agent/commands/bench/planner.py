"""`kb-agent bench planner`: planning time of a domain, cold (a JVM per call) and cached."""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from kb_agent.commands._args import at_least


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain", nargs="?", default="pogostick",
                        help="domain folder or shipped name (default: pogostick)")
    parser.add_argument("--repeats", type=at_least(1), default=5, help="cold solves to time (default: 5)")
    parser.add_argument("--engine", default="enhsp")


def run(args: argparse.Namespace) -> int:
    from kb_agent.pddl import read_dir
    from kb_agent.planning import PlanCache, Planner
    from kb_agent.resources import domain_dir

    kb = read_dir(domain_dir(args.domain))
    cold = []
    for _ in range(args.repeats):
        planner = Planner(args.engine, timeout=30, cache=PlanCache())
        result = planner.solve(kb)
        if not result.solved:
            print(f"{result.status.value}: {result.message}")
            return 1
        cold.append(result.seconds)
    start = time.perf_counter()
    for _ in range(1000):
        planner.solve(kb)
    cached = (time.perf_counter() - start) / 1000
    print(f"{Path(args.domain).name}: plan of {len(result.plan)} steps with {args.engine}")
    print(f"  cold solve (UP read + JVM + search): median {statistics.median(cold):.2f} s, "
          f"min {min(cold):.2f} s over {len(cold)}")
    print(f"  cached solve (format KB + hash + lookup): {cached * 1e3:.2f} ms")
    return 0
