"""The bit-flipping env and its pure, vectorized compute_reward."""

from __future__ import annotations

import numpy as np
from gymnasium.utils.env_checker import check_env

from kb_agent.learning.bitflip import BitFlipEnv, compute_reward


def test_env_passes_gymnasium_checker():
    check_env(BitFlipEnv(6), skip_render_check=True)


def test_compute_reward_is_vectorized_and_matches_one_by_one():
    rng = np.random.default_rng(0)
    achieved = rng.integers(0, 2, (64, 5)).astype(np.float32)
    desired = achieved.copy()
    desired[::2, 0] = 1 - desired[::2, 0]  # every other row differs in one bit
    batch = compute_reward(achieved, desired, {})
    assert batch.shape == (64,) and batch.dtype == np.float32
    assert list(batch[:4]) == [-1.0, 0.0, -1.0, 0.0]
    assert np.array_equal(batch, [compute_reward(a, d, {}) for a, d in zip(achieved, desired)])


def test_compute_reward_is_pure():
    achieved, desired = np.array([[1.0, 0.0]]), np.array([[1.0, 1.0]])
    before = (achieved.copy(), desired.copy())
    first = compute_reward(achieved, desired, {"ignored": True})
    assert np.array_equal(first, compute_reward(achieved, desired, None))
    assert np.array_equal(achieved, before[0]) and np.array_equal(desired, before[1])
    env = BitFlipEnv(2)
    assert np.array_equal(env.unwrapped.compute_reward(achieved, desired, {}), first)


def test_episode_rules_and_info():
    env = BitFlipEnv(4)
    obs, info = env.reset(seed=3)
    assert not np.array_equal(obs["observation"], obs["desired_goal"])
    assert info["action_mask"].dtype == np.bool_ and info["action_mask"].all()
    assert np.array_equal(obs["observation"], obs["achieved_goal"])
    # flipping exactly the wrong bits solves it: reward 0, terminated, success
    wrong = np.flatnonzero(obs["observation"] != obs["desired_goal"])
    for i, bit in enumerate(wrong):
        obs, reward, terminated, truncated, info = env.step(int(bit))
        assert terminated == (i == len(wrong) - 1) and not truncated
    assert reward == 0.0 and info["is_success"]
    # flipping the same bit over and over never succeeds and truncates after n steps
    obs, info = env.reset()
    wrong = int(np.flatnonzero(obs["observation"] != obs["desired_goal"])[0])
    other = (wrong + 1) % 4
    outcomes = [env.step(other) for _ in range(4)]
    assert all(r in (-1.0, 0.0) for _, r, *_ in outcomes)
    assert outcomes[-1][3] or outcomes[-1][2]


def test_same_seed_same_episodes():
    a, b = BitFlipEnv(8), BitFlipEnv(8)
    for seed in (0, 1):
        oa, _ = a.reset(seed=seed)
        ob, _ = b.reset(seed=seed)
        assert all(np.array_equal(oa[k], ob[k]) for k in oa)


def test_docstring_examples():
    import doctest

    import kb_agent.learning.bitflip as module

    assert doctest.testmod(module).failed == 0
