"""`kb-agent run`: the agent through a curriculum of novelties, with a run directory on disk."""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.agent.methods import DEFAULT_METHOD, METHODS
from kb_agent.commands._args import (add_budget_arguments, add_engine_argument, add_novelty_argument,
                                     add_output_arguments, at_least, budget_of, reporter_of)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain", nargs="?", help="domain folder (or give --curriculum)")
    add_novelty_argument(parser, "a novelty to inject; repeat to stack them in order", default=[])
    parser.add_argument("--remove", action="append", dest="novelty", metavar="NAME", type=lambda name: f"-{name}",
                        help="a novelty in force that goes away at this stage (the world before it comes back); "
                             "in order with --novelty (also written --novelty=-NAME)")
    parser.add_argument("--curriculum", help="a curriculum YAML file instead of DOMAIN and --novelty")
    parser.add_argument("--method", default=DEFAULT_METHOD, choices=sorted(METHODS),
                        help="how the agent closes a gap (see docs/cli.md)")
    parser.add_argument("--seed", type=at_least(0), default=0, help="seed of the maps, novelty sampling and networks")
    add_budget_arguments(parser)
    add_engine_argument(parser)
    # None: not given (a curriculum file says its own), so giving one with --curriculum is refused
    parser.add_argument("--episodes", type=at_least(1), default=None,
                        help="task episodes per stage the agent may learn in (default 3)")
    parser.add_argument("--confirm-episodes", type=at_least(0), default=None,
                        help="then, where RL learned an executor, task episodes it is used in, learning on (default 20)")
    parser.add_argument("--eval-episodes", type=at_least(1), default=100,
                        help="evaluation episodes after each stage, learning off")
    parser.add_argument("--run-dir", help="where the run is kept (default runs/<domain>-<method>-s<seed>)")
    parser.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    add_output_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.errors import KBAgentError
    from kb_agent.experiments.curriculum import from_novelties, load_curriculum
    from kb_agent.experiments.probes import read_forgetting
    from kb_agent.experiments.report import write_report
    from kb_agent.experiments.summary import print_summary
    from kb_agent.experiments.runner import RunConfig, run_curriculum

    if args.curriculum:
        given = [name for name, value in (("DOMAIN", args.domain), ("--novelty", args.novelty),
                                          ("--episodes", args.episodes),
                                          ("--confirm-episodes", args.confirm_episodes)) if value not in (None, [])]
        if given:
            raise KBAgentError(f"--curriculum gives the domain, the novelties and the episodes: "
                               f"drop {given[0]} or --curriculum")
        curriculum = load_curriculum(args.curriculum)
    elif args.domain:
        curriculum = from_novelties(args.domain, args.novelty, episodes=3 if args.episodes is None else args.episodes,
                                    confirm=20 if args.confirm_episodes is None else args.confirm_episodes)
    else:
        raise KBAgentError("give a DOMAIN folder (with --novelty NAME ...) or --curriculum FILE")
    config = RunConfig(method=args.method, seed=args.seed, eval_episodes=args.eval_episodes,
                       budget=budget_of(args), engine=args.engine)
    name = f"{Path(curriculum.domain).name}-{args.method}-s{args.seed}"
    run_dir = Path(args.run_dir or Path("runs") / name)
    results = run_curriculum(curriculum, config, run_dir, reporter=reporter_of(args),
                             resume=args.resume)
    print_summary(results, read_forgetting(run_dir))
    report = write_report([run_dir], run_dir / "report.html")
    print(f"run directory: {run_dir}\nreport: {report}")
    return 0 if all(r.recovered for r in results) else 1
