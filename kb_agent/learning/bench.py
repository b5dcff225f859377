"""`kb-agent bench her`: DQN vs HER on bit-flipping with n bits, the HER paper's own test.

Both learners get the same goal-conditioned network, budget and settings; the only difference
is hindsight relabelling. Each run trains until 0.99 success over 100 episodes or the budget,
then its greedy policy is evaluated on fresh seeded episodes. The numbers are printed, never
asserted: tests check the learners, this measures them.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass

# torch and rich are imported inside the functions: `kb-agent bench` imports every target's
# module to build its parser, and `kb-agent bench planner` should not pay for torch.

LEARNERS = ("dqn", "her")
STEPS_PER_BIT = 5_000  # default budget: n bits get 5000 * n environment steps


@dataclass(frozen=True)
class BenchRow:
    """One learner's measured run on one n."""

    n_bits: int
    learner: str
    budget: int
    steps: int
    episodes: int
    reached: bool
    train_success: float
    greedy_success: float
    wall_time: float


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--bits", type=int, nargs="+", default=[5, 10, 15, 20], metavar="N",
                        help="numbers of bits to run (default: 5 10 15 20)")
    parser.add_argument("--steps", type=int, default=None,
                        help=f"step budget per run (default: {STEPS_PER_BIT} x n)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every run (default: 0)")
    parser.add_argument("--eval-episodes", type=int, default=100,
                        help="greedy evaluation episodes per run (default: 100)")
    parser.add_argument("--learners", nargs="+", choices=LEARNERS, default=list(LEARNERS),
                        help="which learners to run (default: both)")
    parser.add_argument("--jobs", type=int, default=2, help="runs in parallel processes (default: 2)")
    parser.add_argument("--final-eps", type=float, default=0.02,
                        help="exploration epsilon after its decay (default: 0.02). Large n need more: "
                             "measured, at n=50 with --final-eps 0.2 --batch-size 256 --steps 250000 HER ends at "
                             "0.95 greedy success (DQN: 0.00; HER at the defaults: 0.02); with so much exploration the "
                             "0.99 training threshold is rarely reached, so runs use their whole budget")
    parser.add_argument("--batch-size", type=int, default=128, help="transitions per gradient step (default: 128)")


def bench_config(kind: str, total_steps: int, seed: int, final_eps: float = 0.02, batch_size: int = 128):
    """The settings both learners share on bit-flipping (after the HER paper: one 256 layer, gamma 0.98)."""
    from kb_agent.learning.config import DQNConfig, HERConfig

    shared = dict(total_steps=total_steps, hidden_sizes=(256,), gamma=0.98, learning_rate=1e-3,
                  buffer_size=100_000, batch_size=batch_size, learning_starts=500, train_freq=4,
                  gradient_steps=1, target_update_interval=500, exploration_initial_eps=1.0,
                  exploration_final_eps=final_eps, exploration_fraction=0.2, seed=seed, num_threads=1)
    return HERConfig(**shared) if kind == "her" else DQNConfig(**shared)


def run_one(kind: str, n_bits: int, total_steps: int, seed: int, eval_episodes: int,
            final_eps: float = 0.02, batch_size: int = 128) -> BenchRow:
    """Train one learner on n bits, then measure its greedy success rate on fresh episodes."""
    from kb_agent.learning.bitflip import BitFlipEnv
    from kb_agent.learning.dqn import DQN
    from kb_agent.learning.her import HER

    config = bench_config(kind, total_steps, seed, final_eps, batch_size)
    if kind == "her":
        learner = HER(config, obs_dim=n_bits, goal_dim=n_bits, n_actions=n_bits)
    else:  # the UVFA baseline of the HER paper: the goal is an input, but nothing is relabelled
        learner = DQN(config, obs_dim=n_bits, n_actions=n_bits, goal_dim=n_bits)
    result = learner.learn(BitFlipEnv(n_bits))
    greedy = learner.evaluate(BitFlipEnv(n_bits), eval_episodes, seed=seed + 1_000_003)
    return BenchRow(n_bits, kind, total_steps, result.steps, result.episodes, result.reached,
                    result.final_success_rate, greedy, result.wall_time)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from kb_agent.errors import KBAgentError

    if min(args.bits) < 1 or (args.steps is not None and args.steps < 1) or min(args.jobs, args.batch_size) < 1:
        raise KBAgentError("bench her: --bits, --steps, --jobs and --batch-size must be >= 1")
    if not 0.0 <= args.final_eps <= 1.0:
        raise KBAgentError(f"bench her: --final-eps must be in [0, 1], got {args.final_eps}")
    settings = (args.seed, args.eval_episodes, args.final_eps, args.batch_size)
    console = Console()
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
    console.print(_table(rows))
    console.print(f"total wall time {time.perf_counter() - start:.0f} s")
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
    for row in sorted(rows, key=lambda r: (r.n_bits, r.learner)):
        table.add_row(str(row.n_bits), row.learner.upper(), f"{row.greedy_success:.2f}", f"{row.train_success:.2f}",
                      str(row.steps), str(row.budget), str(row.episodes), "yes" if row.reached else "no",
                      f"{row.wall_time:.1f}")
    return table
