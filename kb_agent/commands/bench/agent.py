"""`kb-agent bench agent`: steps to the success threshold per novelty, per method.

Each (method, seed) is a resumable run under ``--out`` with the same curriculum, budget and
evaluation; the table reports measured numbers only, and a combined report is written.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.agent.methods import METHODS
from kb_agent.commands._args import add_budget_arguments, add_novelty_argument, at_least, budget_of
from kb_agent.commands.bench._json import add_json_argument, print_json

def add_arguments(parser: argparse.ArgumentParser) -> None:
    from kb_agent.experiments.curriculum import default_curriculum

    shipped = default_curriculum()
    parser.add_argument("--domain", default=shipped.domain,
                        help=f"domain folder or shipped name (default: {shipped.domain})")
    add_novelty_argument(parser, f"novelties in order (default: {' '.join(shipped.novelties())})")
    parser.add_argument("--method", action="append", choices=sorted(METHODS),
                        help="methods to compare (default: all of them)")
    parser.add_argument("--seeds", type=at_least(1), default=1, help="run seeds 0 .. N-1 of each method")
    add_budget_arguments(parser)
    parser.add_argument("--eval-episodes", type=at_least(1), default=100,
                        help="evaluation episodes after each stage, learning off")
    parser.add_argument("--out", default="runs/bench", help="folder of the runs and their report")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.curriculum import default_curriculum
    from kb_agent.experiments.report import write_report
    from kb_agent.terminal import console as terminal_console

    novelties = args.novelty or default_curriculum().novelties()
    methods = args.method or list(METHODS)
    console = terminal_console(stderr=args.json)  # with --json, the progress goes to stderr
    rows = _run(args, novelties, methods, console)
    summary = _summary(rows, novelties, methods)
    report = write_report([Path(args.out) / f"{m}-s{s}" for m, s in rows], Path(args.out) / "report.html")
    if args.json:
        print_json({"settings": {"domain": args.domain, "novelties": novelties, "methods": methods,
                                 "seeds": args.seeds, "budget": budget_of(args), "eval_episodes": args.eval_episodes,
                                 "out": args.out},
                    "runs": [{"method": m, "seed": s, "stages": [_stage(r) for r in results]}
                             for (m, s), results in rows.items()],
                    "summary": summary, "report": str(report)})
        return 0
    console.print(_runs_table(rows, novelties, args.budget))
    console.print(_summary_table(summary, novelties, methods))
    console.print(f"report: {report}")
    return 0


def _run(args: argparse.Namespace, novelties: list[str], methods: list[str], console) -> dict[tuple[str, int], list]:
    """Every (method, seed) run through the curriculum (resumed where it stopped): its stage results."""
    from kb_agent.agent import QuietReporter
    from kb_agent.experiments.curriculum import from_novelties
    from kb_agent.experiments.runner import RunConfig, run_curriculum

    curriculum = from_novelties(args.domain, novelties)
    out = Path(args.out)
    rows: dict[tuple[str, int], list] = {}
    for method in methods:
        for seed in range(args.seeds):
            config = RunConfig(method=method, seed=seed, eval_episodes=args.eval_episodes,
                               budget=budget_of(args))
            with console.status(f"{method} seed {seed} ..."):
                # one plan cache for all: every method meets the same plans, so the same failures
                rows[(method, seed)] = run_curriculum(curriculum, config, out / f"{method}-s{seed}",
                                                      reporter=QuietReporter(), resume=True,
                                                      plan_cache=out / "plan_cache")
    return rows


def _stage(result) -> dict:
    return {"stage": result.stage, "env_steps": result.env_steps, "recovered": result.recovered,
            "eval_success": result.eval_success}


def _runs_table(rows: dict, novelties: list[str], budget: int):
    from rich.table import Table

    table = Table(title=f"env steps after each novelty until evaluation (budget {budget:,} per RL attempt) "
                        "and evaluation success")
    table.add_column("method")
    table.add_column("seed")
    for novelty in novelties:
        table.add_column(novelty)
    for (method, seed), results in rows.items():
        cells = {r.stage: f"{r.env_steps:,}{'' if r.recovered else ' (not recovered)'}  eval {r.eval_success:.2f}"
                 for r in results}
        table.add_row(method, str(seed), *(cells.get(n, "-") for n in novelties))
    return table


def _summary(rows: dict, novelties: list[str], methods: list[str]) -> list[dict]:
    """Per method and novelty over the seeds: median, min and max env steps, and how many seeds
    recovered (evaluation met the threshold) of how many reached the stage; None where none did."""
    from statistics import median

    found = []
    for method in methods:
        for novelty in novelties:
            stages = [r for (m, _), results in rows.items() if m == method for r in results if r.stage == novelty]
            steps = [r.env_steps for r in stages]
            found.append({"method": method, "novelty": novelty, "runs": len(stages),
                          "recovered": sum(r.recovered for r in stages),
                          "env_steps_median": median(steps) if steps else None,
                          "env_steps_min": min(steps, default=None), "env_steps_max": max(steps, default=None)})
    return found


def _summary_table(summary: list[dict], novelties: list[str], methods: list[str]):
    from rich.table import Table

    table = Table(title="over seeds: median env steps \\[min-max], seeds recovered")
    table.add_column("method")
    for novelty in novelties:
        table.add_column(novelty)
    for method in methods:
        cells = [f"{s['env_steps_median']:,.0f} [{s['env_steps_min']:,}-{s['env_steps_max']:,}], "
                 f"{s['recovered']}/{s['runs']}" if s["runs"] else "-"
                 for s in summary if s["method"] == method]
        table.add_row(method, *cells)
    return table
