"""`kb-agent bench TARGET`: benchmarks that print measured numbers (never asserted in tests)."""

from __future__ import annotations

import argparse
import importlib

from kb_agent.commands._args import Parser

# target -> module with `add_arguments(parser)` and `run(args) -> int`, imported only when chosen
TARGETS: dict[str, tuple[str, str]] = {
    "env": ("kb_agent.commands.bench.env", "world steps per second, single and vectorized, and reset time"),
    "planner": ("kb_agent.commands.bench.planner", "one problem planned cold (java -jar), by each planner backend, and cached"),
    "searches": ("kb_agent.commands.bench.searches",
                 "each search of the engine's portfolio on every problem under DIR, and each order's cost"),
    "her": ("kb_agent.commands.bench.her", "DQN vs HER on bit-flipping with n bits"),
    "agent": ("kb_agent.commands.bench.agent", "steps to threshold per novelty, per method"),
    "score": ("kb_agent.commands.bench.score",
              "precision and recall of the operators learned per novelty against the world's rules"),
    "refused": ("kb_agent.commands.bench.refused",
                "a run's KB on the maps where an env action does nothing at the start (its executors' rare case)"),
    "suite": ("kb_agent.commands.bench.suite",
              "every shipped novelty of every world on N seeds: recovered, 0 RL, env steps, scores per world"),
    "curriculum": ("kb_agent.commands.bench.curriculum",
                   "statistics over seeds of a sweep: median, mean, 95% bootstrap CI per novelty and method"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("target", choices=sorted(TARGETS), help="what to measure")
    parser.add_argument("options", nargs=argparse.REMAINDER, help="the target's own options (see TARGET -h)")


def run(args: argparse.Namespace) -> int:
    module_name, help_text = TARGETS[args.target]
    module = importlib.import_module(module_name)
    parser = Parser(prog=f"kb-agent bench {args.target}", description=help_text)
    module.add_arguments(parser)
    return int(module.run(parser.parse_args(args.options)) or 0)
