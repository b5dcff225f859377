"""`kb-agent bench env`: world speed, measured and printed (never asserted)."""

from __future__ import annotations

import argparse
from functools import partial

from kb_agent.commands._args import add_novelty_argument, at_least
from kb_agent.commands.bench._json import add_json_argument, print_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain_dir", nargs="?", default="pogostick",
                        metavar="DOMAIN_DIR", help="domain folder or shipped name (default: pogostick)")
    add_novelty_argument(parser, "novelty applied first (repeatable)", default=[])
    parser.add_argument("--steps", type=at_least(1), default=100_000, help="steps per measurement")
    parser.add_argument("--envs", type=at_least(1), default=8, help="envs in the SyncVectorEnv")
    parser.add_argument("--resets", type=at_least(1), default=500, help="resets timed")
    parser.add_argument("--seed", type=at_least(0), default=0, help="seed of the maps and the random actions")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.world import make_env
    from kb_agent.world.bench import reset_time_ms, single_env_rate, vector_env_rate

    build = partial(make_env, args.domain_dir, novelties=args.novelty)
    single = single_env_rate(build(), args.steps, args.seed)
    vector = vector_env_rate(build, args.envs, args.steps, args.seed)
    reset_ms = reset_time_ms(build(), args.resets, args.seed)
    if args.json:
        print_json({"settings": {"domain": args.domain_dir, "novelties": args.novelty, "steps": args.steps,
                                 "envs": args.envs, "resets": args.resets, "seed": args.seed},
                    "single_env_steps_per_s": single, "vector_env_steps_per_s": vector, "reset_ms": reset_ms})
        return 0
    print(f"world: {args.domain_dir} novelties: {args.novelty or 'none'}")
    print(f"single env:          {single:>10,.0f} steps/s  (random actions, full LiDAR observation + info)")
    print(f"SyncVectorEnv x{args.envs:<3}   {vector:>10,.0f} env steps/s")
    print(f"reset:               {reset_ms:>10.3f} ms (mean of {args.resets})")
    return 0
