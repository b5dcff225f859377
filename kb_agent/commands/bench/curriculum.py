"""`kb-agent bench curriculum SWEEP_DIR`: statistics over seeds of a sweep's runs, as plain text.

Per curriculum, stage and method: how many seeds recovered, and the median and mean with 95%
bootstrap intervals of env steps to recover, final evaluation, planner calls and wall time
(see :mod:`kb_agent.experiments.stats` for how runs that did not recover are shown).
"""

from __future__ import annotations

import argparse

from kb_agent.commands._args import at_least
from kb_agent.commands.bench._json import add_json_argument, print_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("sweep_dirs", nargs="+", metavar="SWEEP_DIR",
                        help="a sweep directory (kb-agent sweep --sweep-dir), or run directories")
    parser.add_argument("--resamples", type=at_least(100), default=10_000, help="bootstrap resamples (default 10000)")
    parser.add_argument("--seed", type=at_least(0), default=0, help="the bootstrap's seed (default 0)")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.stats import CONFIDENCE, collect, figures, table

    groups = collect(args.sweep_dirs)
    if args.json:
        print_json({"settings": {"sweep_dirs": args.sweep_dirs, "resamples": args.resamples, "seed": args.seed,
                                 "confidence": CONFIDENCE},
                    "stages": [s.as_json() for s in figures(groups, resamples=args.resamples, seed=args.seed)]})
    else:
        print(table(groups, resamples=args.resamples, seed=args.seed))
    return 0
