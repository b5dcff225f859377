"""`kb-agent bench refused RUN_DIR ... --action A`: each run's KB on the maps where an env
action does nothing at the start.

A learned executor that repairs a refused action tries that action first and runs its policy
only where it falls short, so its policy is judged where the action is refused: an
`approach` on the few maps where obstacles close its target off, which a stage's 100
evaluation maps hold a handful of (the case it was built for: docs/decisions/evidence.md).
The maps are the first
``--maps`` of the probes' own seed stream where the action, taken at the start, does nothing
in the run's world; runs in the same world at the chosen stage are judged on the same ones
(learning off, a fresh agent). It means most for a refusal the map fixes from the start (a
path walled off); an action refused for what is carried (a tool it needs not held) is
refused nearly everywhere, and the maps it picks are then any maps.
"""

from __future__ import annotations

import argparse

from kb_agent.commands._args import at_least
from kb_agent.commands.bench._json import add_json_argument, print_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run_dirs", nargs="+", metavar="RUN_DIR",
                        help="run directories, or sweep directories holding them")
    parser.add_argument("--action", required=True, help='the env action refused at the start, e.g. "approach X"')
    parser.add_argument("--maps", type=at_least(1), default=40, help="maps to judge each run on (default: 40)")
    parser.add_argument("--stage", help="the stage whose KB is judged, by label (default: each run's last)")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.stats import run_dirs
    from kb_agent.terminal import console as terminal_console

    console = terminal_console(stderr=args.json)  # with --json, the progress goes to stderr
    worlds: dict[tuple, tuple] = {}  # (domain, novelties, step limit) -> the env and its maps, found once
    rows = [_judged(run_dir, args, worlds, console) for run_dir in run_dirs(args.run_dirs)]
    if args.json:
        print_json({"settings": {"action": args.action, "maps": args.maps, "stage": args.stage}, "runs": rows})
    else:
        console.print(_table(rows, args))
    return 0


def _judged(run_dir, args: argparse.Namespace, worlds: dict, console) -> dict:
    """One run's chosen stage: its own evaluation, and how many of the refused maps its KB won."""
    from kb_agent.errors import KBAgentError
    from kb_agent.experiments.curriculum import Curriculum
    from kb_agent.experiments.probes import probe_maps, refused_maps
    from kb_agent.experiments.rundir import load_results, stage_dir
    from kb_agent.experiments.runner import RunConfig
    from kb_agent.files import read_json
    from kb_agent.planning import PlanCache
    from kb_agent.world import make_env

    saved = read_json(run_dir / "config.json")
    curriculum, config = Curriculum.model_validate(saved["curriculum"]), RunConfig(**saved["config"])
    results = load_results(run_dir)
    chosen = [r for r in results if args.stage in (None, r.stage)][-1:]
    if not chosen:
        wanted = f"no stage {args.stage!r} done" if args.stage else "no stage done yet"
        raise KBAgentError(f"{run_dir}: {wanted} (stages: {', '.join(r.stage for r in results) or 'none'})")
    result = chosen[0]
    key = (curriculum.domain_dir(), tuple(curriculum.novelties_at(result.index)), config.max_steps)
    if key not in worlds:
        env = make_env(key[0], list(key[1]), max_steps=key[2])
        with console.status(f"finding {args.maps} maps where {args.action!r} does nothing ..."):
            worlds[key] = env, refused_maps(env, args.action, args.maps)
    env, maps = worlds[key]
    with console.status(f"{run_dir} ..."):
        won = probe_maps(stage_dir(run_dir, result.index, result.stage), env, maps, config,
                         config.planner(PlanCache(run_dir / "plan_cache")))
    return {"run_dir": str(run_dir), "stage": result.stage, "eval_success": result.eval_success,
            "eval_episodes": result.eval_episodes, "won": won, "maps": len(maps), "won_share": won / len(maps),
            "map_seeds": maps}


def _table(rows: list[dict], args: argparse.Namespace):
    from rich.table import Table

    table = Table(title=f"success on the first {args.maps} maps where {args.action!r} does nothing at the start")
    for column in ("run", "stage", "evaluation (its own maps)", "refused maps won"):
        table.add_column(column)
    for r in rows:
        table.add_row(r["run_dir"], r["stage"], f"{r['eval_success']:.2f} ({r['eval_episodes']})",
                      f"{r['won']}/{r['maps']} ({r['won_share']:.2f})")
    return table
