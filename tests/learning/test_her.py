"""Hindsight relabelling: relabelled goals come from the episode's future, rewards fit them."""

from __future__ import annotations

import numpy as np
import pytest

from kb_agent.errors import KBAgentError
from kb_agent.learning.bitflip import BitFlipEnv, compute_reward
from kb_agent.learning.config import HERConfig
from kb_agent.learning.her import HER, HindsightReplayBuffer

GOAL_DIM = 3


def episode(length: int, start_value: float) -> dict[str, np.ndarray]:
    """An episode whose achieved goal after step t is (v+t) in every bit: easy to trace back."""
    values = start_value + np.arange(length, dtype=np.float32)
    achieved = np.repeat(values[:, None], GOAL_DIM, axis=1)
    return {"observations": achieved - 1, "next_observations": achieved,
            "desired_goals": np.full((length, GOAL_DIM), -99.0, np.float32),
            "next_achieved_goals": achieved, "actions": np.arange(length) % 2,
            "rewards": np.full(length, -1.0, np.float32), "terminated": np.zeros(length, np.float32),
            "next_masks": np.ones((length, 2), bool)}


def buffer(capacity=100, k=4, strategy="future", seed=0) -> HindsightReplayBuffer:
    buf = HindsightReplayBuffer(capacity, GOAL_DIM, GOAL_DIM, 2, k, strategy, np.random.default_rng(seed))
    buf.compute_reward = compute_reward
    return buf


def check_batch(batch, episodes: list[tuple[float, int]], strategy="future"):
    """Every row's goal is the real one or one achieved at/after its step in its own episode."""
    relabelled = 0
    for row in range(len(batch.actions)):
        obs, goal = batch.inputs[row, :GOAL_DIM], batch.inputs[row, GOAL_DIM:]
        next_obs = batch.next_inputs[row, :GOAL_DIM]
        assert np.array_equal(batch.next_inputs[row, GOAL_DIM:], goal)  # same goal in s and s'
        now = next_obs[0]
        if goal[0] == -99.0:
            assert batch.rewards[row] == -1.0 and batch.terminated[row] == 0.0
            continue
        relabelled += 1
        start, length = next(e for e in episodes if e[0] <= now < e[0] + e[1])
        last = start + length - 1
        assert now <= goal[0] <= last, "a future goal must come later in the same episode"
        if strategy == "final":
            assert goal[0] == last
        expected = compute_reward(next_obs, goal)
        assert batch.rewards[row] == expected
        assert batch.terminated[row] == (expected == 0.0)
        assert np.array_equal(obs, next_obs - 1)
    return relabelled


@pytest.mark.parametrize("strategy", ["future", "final"])
def test_relabelled_goals_and_rewards(strategy):
    buf = buffer(strategy=strategy)
    episodes = [(0.0, 5), (100.0, 8), (200.0, 1)]
    for start, length in episodes:
        buf.add_episode(episode(length, start))
    batch = buf.sample(2000)
    relabelled = check_batch(batch, episodes, strategy)
    assert relabelled / 2000 == pytest.approx(4 / 5, abs=0.04)  # k/(k+1) with k = 4
    # relabelling with the goal reached at the very next state gives reward 0 and ends it
    assert (batch.rewards == 0.0).any() and (batch.terminated == 1.0).any()


def test_n_step_returns_sum_within_the_episode_until_the_goal():
    """With n_step 3, a target sums up to 3 rewards of the same episode under its goal, stops
    where that goal is reached (terminated, no bootstrap) or the episode ends, and bootstraps
    from the state it stopped at with gamma ** steps."""
    gamma, n = 0.9, 3
    buf = HindsightReplayBuffer(100, GOAL_DIM, GOAL_DIM, 2, 1, "future", np.random.default_rng(0),
                                n_step=n, gamma=gamma)
    buf.compute_reward = compute_reward
    buf.add_episode(episode(5, 0.0))  # the state after step t achieves t: goal g is reached at step g
    batch = buf.sample(2000)
    kinds = set()
    for row in range(2000):
        step, goal = batch.inputs[row, 0] + 1, batch.inputs[row, GOAL_DIM]
        reached = goal != -99.0 and goal - step < n
        steps = int(goal - step + 1) if reached else int(min(n, 5 - step))
        assert batch.next_inputs[row, 0] == step + steps - 1  # the state it bootstraps from
        assert batch.rewards[row] == pytest.approx(-sum(gamma ** j for j in range(steps - reached)))
        assert batch.terminated[row] == float(reached)
        assert batch.discounts[row] == pytest.approx(gamma ** steps)
        kinds.add((goal == -99.0, bool(reached), steps))
    assert {(True, False, 3), (True, False, 1), (False, True, 1), (False, True, 3), (False, False, 3)} <= kinds


def test_a_success_share_of_the_batch_comes_from_successes_with_their_real_goal():
    """Of 300 stored steps, 4 are of the one episode that reached its real goal: with
    success_share 0.25, a quarter of the batch replays them with that goal; without it,
    about 1 in 75 rows would."""
    buf = HindsightReplayBuffer(400, GOAL_DIM, GOAL_DIM, 2, 1, "future", np.random.default_rng(0),
                                success_share=0.25)
    buf.compute_reward = compute_reward
    for i in range(37):
        buf.add_episode(episode(8, 100.0 * (i + 1)))
    won = episode(4, 0.0) | {"rewards": np.array([-1, -1, -1, 0], np.float32),
                              "terminated": np.array([0, 0, 0, 1], np.float32)}
    buf.add_episode(won, success=True)
    batch = buf.sample(4000)
    from_success = batch.inputs[:, 0] < 4  # the won episode's observations are -1 .. 2
    assert from_success.mean() == pytest.approx(0.25 + 0.75 * 4 / 300, abs=0.03)
    real_goal = batch.inputs[:, GOAL_DIM] == -99.0
    assert real_goal[from_success].mean() > 0.95  # relabelled only when drawn uniformly (1 in 150)
    last = from_success & real_goal & (batch.inputs[:, 0] == 2)
    assert last.any() and (batch.rewards[last] == 0).all() and (batch.terminated[last] == 1).all()


def test_ring_overwrite_keeps_future_goals_inside_their_episode():
    buf = buffer(capacity=12)
    episodes = [(float(100 * i), length) for i, length in enumerate([5, 4, 6, 3, 5])]
    for start, length in episodes:
        buf.add_episode(episode(length, start))
    assert len(buf) == 12
    check_batch(buf.sample(3000), episodes)


def test_k_zero_never_relabels():
    buf = buffer(k=0)
    buf.add_episode(episode(6, 0.0))
    assert (buf.sample(500).inputs[:, GOAL_DIM:] == -99.0).all()


def test_her_needs_a_goal_and_a_compute_reward(fast_config):
    with pytest.raises(KBAgentError, match="goal"):
        HER(fast_config(HERConfig), obs_dim=4, goal_dim=0, n_actions=4)

    class NoReward(BitFlipEnv):
        compute_reward = None

    learner = HER(fast_config(HERConfig), obs_dim=4, goal_dim=4, n_actions=4)
    with pytest.raises(KBAgentError, match="compute_reward"):
        learner.learn(NoReward(4))


def bitflip_8_config(fast_config, **overrides) -> HERConfig:
    # Measured: HER reaches 0.95 in about 3,600 steps on seeds 0-2; without relabelling the same
    # learner is at 0.02-0.05 after 15,000.
    return fast_config(HERConfig, total_steps=8_000, hidden_sizes=(128,), gamma=0.98, batch_size=128,
                       train_freq=4, target_update_interval=500, learning_starts=500,
                       exploration_fraction=0.2, success_window=100, success_threshold=0.95, **overrides)


def test_her_solves_bitflip_8(fast_config):
    learner = HER(bitflip_8_config(fast_config), obs_dim=8, goal_dim=8, n_actions=8)
    result = learner.learn(BitFlipEnv(8))
    assert result.reached, f"HER stayed at {result.final_success_rate:.2f} after {result.steps} steps"
    assert learner.evaluate(BitFlipEnv(8), episodes=100, seed=12345) >= 0.9


def test_without_relabelling_bitflip_8_is_not_solved(fast_config):
    """The contrast that shows the relabelling, not the network or the settings, does the work."""
    learner = HER(bitflip_8_config(fast_config, n_sampled_goal=0), obs_dim=8, goal_dim=8, n_actions=8)
    result = learner.learn(BitFlipEnv(8))
    assert not result.reached and result.final_success_rate < 0.3


@pytest.mark.slow
def test_her_beats_dqn_at_12_bits():
    """The bench's claim on one n, with its settings: HER reaches 0.99, the same DQN does not."""
    from kb_agent.learning.bench import run_one

    her, dqn = run_one("her", 12, 40_000, 0, 100), run_one("dqn", 12, 40_000, 0, 100)
    assert her.reached and her.greedy_success >= 0.95
    assert not dqn.reached and dqn.greedy_success < 0.5
