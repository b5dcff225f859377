"""`kb-agent bench env`: world speed, measured and printed (never asserted).

Random actions (drawn up front, so the figure is the env's, not the sampler's), the full
observation and info every step, episodes reset when they end.
"""

from __future__ import annotations

import argparse
import time
from functools import partial

import gymnasium
import numpy as np

from kb_agent.world import DOMAINS_DIR, make_env


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain_dir", nargs="?", default=str(DOMAINS_DIR / "pogostick"),
                        metavar="DOMAIN_DIR", help="domain folder (default: pogostick)")
    parser.add_argument("--novelty", action="append", default=[], metavar="NAME",
                        help="novelty applied first (repeatable)")
    parser.add_argument("--steps", type=int, default=100_000, help="steps per measurement")
    parser.add_argument("--envs", type=int, default=8, help="envs in the SyncVectorEnv")
    parser.add_argument("--resets", type=int, default=500, help="resets timed")
    parser.add_argument("--seed", type=int, default=0)


def run(args: argparse.Namespace) -> int:
    build = partial(make_env, args.domain_dir, novelties=args.novelty)
    single = single_env_rate(build(), args.steps, args.seed)
    vector = vector_env_rate(build, args.envs, args.steps, args.seed)
    reset_ms = reset_time_ms(build(), args.resets, args.seed)
    print(f"world: {args.domain_dir} novelties: {args.novelty or 'none'}")
    print(f"single env:          {single:>10,.0f} steps/s  (random actions, full LiDAR observation + info)")
    print(f"SyncVectorEnv x{args.envs:<3}   {vector:>10,.0f} env steps/s")
    print(f"reset:               {reset_ms:>10.3f} ms (mean of {args.resets})")
    return 0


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
