"""`kb-agent bench TARGET`: benchmarks that print measured numbers (never asserted in tests)."""

from __future__ import annotations

import argparse
import importlib

# target -> module with `add_arguments(parser)` and `run(args) -> int`
TARGETS: dict[str, tuple[str, str]] = {
    "env": ("kb_agent.world.bench", "world steps per second, single and vectorized, and reset time"),
    "planner": ("kb_agent.planning.bench", "planning time, cold and cached"),
    "her": ("kb_agent.learning.bench", "DQN vs HER on bit-flipping with n bits"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="target", required=True, metavar="TARGET")
    for name, (module, help_text) in TARGETS.items():
        target = sub.add_parser(name, help=help_text, description=help_text)
        target.set_defaults(_bench_module=module)
        importlib.import_module(module).add_arguments(target)


def run(args: argparse.Namespace) -> int:
    return int(importlib.import_module(args._bench_module).run(args) or 0)
