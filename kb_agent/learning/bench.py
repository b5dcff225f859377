"""DQN vs HER on bit-flipping with n bits, the HER paper's own test (`kb-agent bench her`).

Both learners get the same goal-conditioned network, budget and settings; the only difference
is hindsight relabelling. Each run trains until 0.99 success over 100 episodes or the budget,
then its greedy policy is evaluated on fresh seeded episodes. The numbers are printed, never
asserted: tests check the learners, this measures them.
"""

from __future__ import annotations

from dataclasses import dataclass

# torch is imported inside the functions: runs go to spawned worker processes.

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
