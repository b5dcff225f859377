"""World speed, measured (for `kb-agent bench env`; printed, never asserted).

Random actions (drawn up front, so the figure is the env's, not the sampler's), the full
observation and info every step, episodes reset when they end.
"""

from __future__ import annotations

import time

import gymnasium
import numpy as np



def single_env_rate(env, steps: int, seed: int) -> float:
    actions = np.random.default_rng(seed).integers(env.action_space.n, size=steps).tolist()
    env.reset(seed=seed)
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - start)


def vector_env_rate(build, n_envs: int, steps: int, seed: int) -> float:
    envs = gymnasium.vector.SyncVectorEnv([build for _ in range(n_envs)])
    envs.reset(seed=seed)
    batches = max(steps // n_envs, 1)
    actions = np.random.default_rng(seed).integers(envs.single_action_space.n, size=(batches, n_envs))
    start = time.perf_counter()
    for batch in actions:
        envs.step(batch)
    elapsed = time.perf_counter() - start
    envs.close()
    return batches * n_envs / elapsed


def reset_time_ms(env, resets: int, seed: int) -> float:
    start = time.perf_counter()
    for i in range(resets):
        env.reset(seed=seed + i)
    return (time.perf_counter() - start) / resets * 1000
