"""`kb-agent sweep`: a grid of curricula x methods x seeds, run in parallel, one directory per run.

The settings come from the options, else from the curriculum file's ``sweep:`` block, else
the defaults of ``kb-agent run``. Everything (methods, novelties, worlds, budget, the run
directories, the Ray address) is checked before the first run starts; ``--dry-run`` stops
there and prints the grid and what it would cost. Exit status 1 when a run failed.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from kb_agent.agent.methods import DEFAULT_METHOD, METHODS, LearningBudget
from kb_agent.commands._args import add_budget_arguments, add_engine_argument, at_least


def method_list(text: str) -> list[str]:
    """``--methods a,b``: known methods, each once."""
    names = [name.strip() for name in text.split(",") if name.strip()]
    unknown = [name for name in names if name not in METHODS]
    if not names or unknown:
        raise argparse.ArgumentTypeError(f"unknown method {', '.join(unknown) or repr(text)}; "
                                         f"expected a comma-separated list of {', '.join(METHODS)}")
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"a method is named twice in {text!r}")
    return names


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("curricula", nargs="+", metavar="CURRICULUM",
                        help="curriculum YAML files (an optional sweep: block gives methods, seeds, budget)")
    parser.add_argument("--methods", type=method_list, help=f"comma-separated methods (default {DEFAULT_METHOD})")
    parser.add_argument("--seeds", type=at_least(1), help="run seeds 0 .. N-1 (default 1)")
    parser.add_argument("--workers", type=at_least(1),
                        help="runs at a time (default: one per core; on a Ray cluster, what it schedules)")
    parser.add_argument("--backend", choices=("local", "ray"), default="local",
                        help="local processes, or Ray tasks (pip install 'ray==2.60.1', or pip install -e '.[ray]' "
                             "in a checkout)")
    parser.add_argument("--address", help="a Ray cluster: HOST:PORT, ray://HOST:PORT or auto "
                                          "(default: start a local Ray instance)")
    parser.add_argument("--sweep-dir", help="where the runs are kept (default sweeps/<curriculum name>)")
    parser.add_argument("--eval-episodes", type=at_least(1), help="evaluation episodes after each stage (default 100)")
    add_budget_arguments(parser)
    add_engine_argument(parser)
    parser.set_defaults(budget=None, episode_steps=None, action_models=None)  # None: not given, the file's counts
    parser.add_argument("--dry-run", action="store_true", help="print the grid and its cost, run nothing")


MAX_RUNS = 100_000  # runs a sweep may hold: each is a directory, and the grid is printed and checked whole


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.sweep import check_backend, check_sweep, cost

    check_backend(args.backend, args.address)
    runs, sweep_dir = _grid(args)
    check_sweep(runs)
    _print_grid(runs, sweep_dir)
    _print_cost(cost(runs))
    if args.dry_run:
        return 0
    return _run(runs, sweep_dir, args)


def _grid(args: argparse.Namespace):
    from kb_agent.errors import KBAgentError
    from kb_agent.experiments.curriculum import SweepSpec, load_curriculum
    from kb_agent.experiments.runner import RunConfig
    from kb_agent.experiments.sweep import grid

    labels = [Path(path).stem for path in args.curricula]
    if len(set(labels)) != len(labels):
        raise KBAgentError(f"two curricula have the same name among {', '.join(args.curricula)}: rename one")
    sweep_dir = Path(args.sweep_dir or Path("sweeps") / "+".join(labels))
    runs = []
    for label, path in zip(labels, args.curricula):
        curriculum = load_curriculum(path)
        spec = curriculum.sweep or SweepSpec(methods=[DEFAULT_METHOD])
        budget, eval_episodes = _budget(args, spec.budget), args.eval_episodes or spec.eval_episodes

        def make_config(method: str, seed: int, budget=budget, eval_episodes=eval_episodes) -> RunConfig:
            return RunConfig(method=method, seed=seed, eval_episodes=eval_episodes, budget=budget,
                             engine=args.engine)

        size = len(args.methods or spec.methods) * (args.seeds or spec.seeds)
        if len(runs) + size > MAX_RUNS:
            raise KBAgentError(f"a sweep of {len(runs) + size:,} runs or more: at most {MAX_RUNS:,} runs in one "
                               "sweep (fewer --seeds, or split the grid)")
        runs += grid(label, curriculum, args.methods or spec.methods, range(args.seeds or spec.seeds),
                     sweep_dir, make_config, spec.eval_every)
    return sorted(runs, key=lambda run: run.config.seed), sweep_dir


def _budget(args: argparse.Namespace, given: dict) -> dict:
    """The sweep block's budget with the options given on top, and the three budget options
    always written out: a run's config.json is then the same whether a value came from the
    file, an option or a default, and a second sweep finds the runs of the first."""
    options = {"total_steps": args.budget, "episode_steps": args.episode_steps, "action_models": args.action_models}
    defaults = {name: getattr(LearningBudget(), name) for name in options}
    return defaults | given | {name: value for name, value in options.items() if value is not None}


def _print_grid(runs, sweep_dir: Path) -> None:
    from kb_agent.experiments.sweep import is_complete

    cells: dict[tuple[str, str], list] = {}
    for run in runs:
        cells.setdefault((run.label, run.config.method), []).append(run)
    first, curricula = runs[0], len({r.label for r in runs})
    print(f"sweep of {len(runs)} runs in {sweep_dir}: {curricula} curricul{'um' if curricula == 1 else 'a'} x "
          f"{len({r.config.method for r in runs})} methods x {len({r.config.seed for r in runs})} seeds; "
          f"{first.config.eval_episodes} evaluation episodes per stage; budget "
          + ", ".join(f"{name} {value}" for name, value in first.config.budget.items()))
    for (label, method), group in cells.items():
        seeds = [r.config.seed for r in group]
        done = sum(is_complete(r) for r in group)
        stages = " -> ".join(s.label for s in group[0].curriculum.stages)
        print(f"  {label}  {method:<13} seeds {min(seeds)}-{max(seeds)}  {done} complete, "
              f"{len(group) - done} to run   ({stages})")


def _print_cost(c) -> None:
    print(f"cost at most, one learning attempt of the whole budget per learning stage "
          f"({c.learning_stages:,} of {c.stages:,} stages):")
    print(f"  training               {c.training_steps:>15,} env steps")
    print(f"  evaluation per stage   {c.eval_steps:>15,} env steps ({c.eval_episodes:,} episodes)")
    if c.schedule_episodes:
        times = c.schedule_steps / max(c.training_steps, 1)
        print(f"  evaluation during learning (the protocol's eval_every) {c.schedule_steps:,} env steps "
              f"({c.schedule_episodes:,} episodes, {times:.1f}x the training); not run: runs evaluate after each stage")


def _run(runs, sweep_dir: Path, args: argparse.Namespace) -> int:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from kb_agent.experiments.sweep import run_sweep

    start = time.perf_counter()
    failed = []
    columns = (TextColumn("[bold]sweep"), BarColumn(), MofNCompleteColumn(),
               TextColumn("runs, {task.fields[failed]} failed"), TimeElapsedColumn())
    with Progress(*columns) as progress:
        task = progress.add_task("sweep", total=len(runs), failed=0)

        def on_outcome(outcome) -> None:
            if outcome.status == "failed":
                failed.append(outcome)
                progress.console.print(f"[red]failed[/]  {outcome.name}: {outcome.error}", highlight=False)
                if getattr(args, "debug", False) and outcome.details:
                    progress.console.print(outcome.details, highlight=False, markup=False)
            else:
                progress.console.print(f"{outcome.status:<8} {outcome.name}: {outcome.recovered}/{outcome.stages} "
                                       f"stages recovered" + (f", {outcome.seconds:,.0f} s" if outcome.seconds else ""),
                                       highlight=False)
            progress.update(task, advance=1, failed=len(failed))

        outcomes = run_sweep(runs, args.backend, args.workers, args.address, on_outcome)
    counts = {status: sum(o.status == status for o in outcomes) for status in ("done", "skipped", "failed")}
    print(f"{len(outcomes)} runs: {counts['done']} done, {counts['skipped']} complete before, "
          f"{counts['failed']} failed in {time.perf_counter() - start:,.1f} s; "
          f"statistics: kb-agent bench curriculum {sweep_dir}")
    for outcome in failed:
        print(f"  failed {outcome.name}: {outcome.error}")
    return 1 if failed else 0
