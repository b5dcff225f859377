"""`kb-agent bench her`: DQN vs HER on bit-flipping with n bits, measured and printed."""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict

from kb_agent.commands._args import at_least, fraction
from kb_agent.commands.bench._json import add_json_argument, print_json
from kb_agent.learning.bench import LEARNERS, STEPS_PER_BIT, BenchRow, run_one


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--bits", type=at_least(1), nargs="+", default=[5, 10, 15, 20], metavar="N",
                        help="numbers of bits to run (default: 5 10 15 20)")
    parser.add_argument("--steps", type=at_least(1), default=None,
                        help=f"step budget per run (default: {STEPS_PER_BIT} x n)")
    parser.add_argument("--seed", type=at_least(0), default=0, help="seed of every run (default: 0)")
    parser.add_argument("--eval-episodes", type=at_least(1), default=100,
                        help="greedy evaluation episodes per run (default: 100)")
    parser.add_argument("--learners", nargs="+", choices=LEARNERS, default=list(LEARNERS),
                        help="which learners to run (default: both)")
    parser.add_argument("--jobs", type=at_least(1), default=2, help="runs in parallel processes (default: 2)")
    parser.add_argument("--final-eps", type=fraction, default=0.02,
                        help="exploration epsilon after its decay (default: 0.02). Large n need more: "
                             "measured, at n=50 with --final-eps 0.2 --batch-size 256 --steps 250000 HER ends at "
                             "0.95 greedy success (DQN: 0.00; HER at the defaults: 0.02); with so much exploration the "
                             "0.99 training threshold is rarely reached, so runs use their whole budget")
    parser.add_argument("--batch-size", type=at_least(1), default=128, help="transitions per gradient step (default: 128)")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.terminal import console as terminal_console

    settings = (args.seed, args.eval_episodes, args.final_eps, args.batch_size)
    console = terminal_console(stderr=args.json)  # with --json, the progress goes to stderr
    # Longest runs first, so parallel workers finish together.
    runs = sorted(((learner, n, args.steps or STEPS_PER_BIT * n) for n in args.bits for learner in args.learners),
                  key=lambda r: -r[2])
    console.print(f"bit-flipping: {len(runs)} runs, seed {args.seed}, final epsilon {args.final_eps}, "
                  f"batch {args.batch_size}, {args.jobs} job(s)")
    start = time.perf_counter()
    rows = []
    if args.jobs == 1:
        for learner, n, steps in runs:
            rows.append(_report(console, run_one(learner, n, steps, *settings)))
    else:
        import multiprocessing

        # spawn: a forked child would inherit torch's thread pool state from the parent
        with ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
            futures = [pool.submit(run_one, learner, n, steps, *settings) for learner, n, steps in runs]
            rows = [_report(console, f.result()) for f in as_completed(futures)]
    rows.sort(key=lambda r: (r.n_bits, r.learner))
    wall_time = time.perf_counter() - start
    if args.json:
        print_json({"settings": {"bits": args.bits, "steps": args.steps, "steps_per_bit": STEPS_PER_BIT,
                                 "seed": args.seed, "eval_episodes": args.eval_episodes, "learners": args.learners,
                                 "jobs": args.jobs, "final_eps": args.final_eps, "batch_size": args.batch_size},
                    "rows": [asdict(row) for row in rows], "wall_time": wall_time})
        return 0
    console.print(_table(rows))
    console.print(f"total wall time {wall_time:.0f} s")
    return 0


def _report(console, row: BenchRow) -> BenchRow:
    console.print(f"  done: {row.learner} n={row.n_bits}: greedy {row.greedy_success:.2f} "
                  f"after {row.steps} steps ({row.wall_time:.0f} s)")
    return row


def _table(rows: list[BenchRow]):
    from rich.table import Table

    table = Table(title="DQN vs HER on bit-flipping",
                  caption="greedy: success of the greedy policy on fresh episodes; train: success over the "
                          "last 100 training episodes; reached: train success hit 0.99 within the budget; "
                          "wall: seconds of training")
    for column in ("n", "learner", "greedy", "train", "steps", "budget", "episodes", "reached", "wall"):
        table.add_column(column, justify="left" if column == "learner" else "right", no_wrap=True)
    for row in rows:
        table.add_row(str(row.n_bits), row.learner.upper(), f"{row.greedy_success:.2f}", f"{row.train_success:.2f}",
                      str(row.steps), str(row.budget), str(row.episodes), "yes" if row.reached else "no",
                      f"{row.wall_time:.1f}")
    return table
