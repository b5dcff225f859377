"""`kb-agent bench suite`: every shipped novelty of every world on N seeds, summed up in two
tables (per world and for all; per novelty). What a run is and what is counted:
:mod:`kb_agent.experiments.suite`. The runs are a sweep under ``--out``, so a second call
resumes the first, and its tables are read back from the run directories. Exit status 1
when a run failed (it is in the tables, as not recovered); an unrecovered run is a
measurement, not an error.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

from kb_agent import version
from kb_agent.agent.methods import DEFAULT_METHOD, METHODS, LearningBudget
from kb_agent.commands._args import add_budget_arguments, at_least, budget_of
from kb_agent.commands.bench._json import print_json


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--world", action="append", metavar="W", help="only this world's novelties (repeatable)")
    parser.add_argument("--novelty", action="append", metavar="NAME",
                        help="only this shipped novelty, after what it requires (repeatable)")
    parser.add_argument("--seeds", type=at_least(1), default=3, help="run seeds 0 .. N-1 of each novelty")
    parser.add_argument("--method", default=DEFAULT_METHOD, choices=sorted(METHODS), help="how the agent closes a gap")
    add_budget_arguments(parser)
    parser.add_argument("--eval-episodes", type=at_least(1), default=100,
                        help="evaluation episodes after each stage, learning off")
    parser.add_argument("--workers", type=at_least(1), help="runs at a time (default: one per core)")
    parser.add_argument("--out", default="runs/suite", help="folder of the runs (a second call resumes them)")
    parser.add_argument("--markdown", metavar="PATH", help="also write both tables as markdown, with the command line")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON document (settings, rows per world, novelty and run) instead of tables; "
                             "progress goes to stderr")


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.runner import RunConfig
    from kb_agent.experiments.suite import by_novelty, by_world, select, shipped_suite, suite_runs
    from kb_agent.experiments.sweep import check_sweep, is_complete

    novelties = select(shipped_suite(), args.world or (), args.novelty or ())
    budget = budget_of(args)
    runs = suite_runs(novelties, args.method, args.seeds, Path(args.out), lambda method, seed: RunConfig(
        method=method, seed=seed, eval_episodes=args.eval_episodes, budget=budget, extras=False))
    check_sweep(runs)
    progress = sys.stderr if args.json else sys.stdout
    print(f"suite: {len(novelties)} novelties x {args.seeds} seeds = {len(runs)} runs in {args.out}, "
          f"{sum(map(is_complete, runs))} complete before; {_settings(args)}", file=progress, flush=True)
    rows = _run(runs, {n.label: n for n in novelties}, args.workers, progress)
    worlds, each = by_world(rows), by_novelty(rows)
    sheets = [world_sheet(worlds, args), novelty_sheet(each)]
    if args.json:
        print_json({"settings": _settings_json(args), "command": command_line(args),
                    "worlds": [s.as_json() for s in worlds], "novelties": [s.as_json() for s in each],
                    "runs": [r.as_json() for r in rows]})
    else:
        _print(sheets, rows)
    if args.markdown:
        Path(args.markdown).write_text(markdown(sheets, rows, command_line(args)))
        print(f"markdown: {args.markdown}", file=progress)
    return 1 if any(r.status == "failed" for r in rows) else 0


def _run(runs, novelties: dict, workers: int | None, stream) -> list:
    """Every run through the sweep, a line per run as it ends; the rows in the runs' order."""
    from kb_agent.experiments.suite import read_row
    from kb_agent.experiments.sweep import run_sweep

    named, rows = {run.name: run for run in runs}, {}

    def on_outcome(outcome) -> None:
        run = named[outcome.name]
        row = rows[outcome.name] = read_row(novelties[run.label], run, outcome)
        print(f"[{len(rows)}/{len(runs)}] {_progress(row)}; {len(runs) - len(rows)} left", file=stream, flush=True)

    run_sweep(runs, "local", workers, None, on_outcome)
    return [rows[run.name] for run in runs]


def _progress(row) -> str:
    head = f"{row.world}/{row.novelty} seed {row.seed}: "
    if row.result is None:
        return head + f"FAILED: {row.error}"
    r = row.result
    when = "complete before" if row.status == "skipped" else f"{row.seconds:,.0f} s"
    return head + (f"{'recovered' if r.recovered else 'NOT recovered'} (eval {r.eval_success:.2f}), "
                   f"{r.env_steps:,} env steps, {r.learning_steps:,} RL steps, {when}"
                   + (f" ({row.error})" if row.error else ""))


# --- the tables ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Sheet:
    """A table as text cells, printed by rich or written as markdown."""

    title: str
    caption: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


def _n(value) -> str:
    if value is None:
        return "-"
    return f"{value:,.0f}" if float(value).is_integer() else f"{value:,.1f}"


def _spread(summary, name: str, form=_n) -> str:
    values = summary.values(name)
    return f"{form(summary.median(name))} [{form(min(values))}-{form(max(values))}]" if values else "-"


def world_sheet(summaries: list, args: argparse.Namespace) -> Sheet:
    threshold = LearningBudget(**budget_of(args)).success_threshold
    columns = ("world", "runs", "failed", "recovered", "0 RL", "env steps median", "env steps p90",
               "experiments median", "experiments total", "planner calls median", "pre P", "pre R", "eff P", "eff R")
    rows = tuple((s.label, str(s.runs), str(s.failed), f"{s.recovered}/{s.runs}", f"{s.zero_rl}/{s.runs}",
                  _n(s.median("env_steps")), _n(s.p90("env_steps")), _n(s.median("experiments")),
                  _n(sum(s.values("experiments"))), _n(s.median("planner_calls")),
                  *(str(s.ratio(name)) for name in ("pre_precision", "pre_recall", "eff_precision", "eff_recall")))
                 for s in summaries)
    caption = (f"Each run: the plain world, what the novelty requires, then the novelty; only the novelty's own "
               f"stage is counted. recovered: its evaluation met the success threshold ({threshold}); 0 RL: "
               "recovered with no RL env steps; env steps: every env step after the novelty until evaluation "
               "(p90 by nearest rank); experiments and planner calls per run; P/R: the learned operators' "
               "precision and recall of preconditions and effects against the rules the novelty adds or "
               "changes (bench score), summed as literal counts over the scored runs. A failed run counts as "
               "not recovered; medians and scores are over the runs that finished.")
    return Sheet(f"kb-agent bench suite: {_settings(args)}", caption, columns, rows)


def novelty_sheet(summaries: list) -> Sheet:
    columns = ("novelty", "seeds recovered", "0 RL", "failed", "env steps median [min-max]",
               "RL steps median [min-max]", "eval median [min-max]")
    rows = tuple((s.label, f"{s.recovered}/{s.runs}", f"{s.zero_rl}/{s.runs}", str(s.failed),
                  _spread(s, "env_steps"), _spread(s, "learning_steps"),
                  _spread(s, "eval_success", lambda v: f"{v:.2f}"))
                 for s in summaries)
    return Sheet("per novelty, over its seeds", "RL steps: env steps RL executors took while learning (the "
                 "paper's count); eval: evaluation success, learning off", columns, rows)


def _failures(rows: list) -> list[str]:
    return [f"{r.world}/{r.novelty} seed {r.seed}: {r.error}" for r in rows if r.error]


def _print(sheets: list[Sheet], rows: list) -> None:
    from rich.markup import escape
    from rich.table import Table

    from kb_agent.terminal import console as terminal_console

    console = terminal_console()
    for sheet in sheets:  # the cells are text, not markup: "[min-max]" is shown, not taken as a style
        table = Table(title=escape(sheet.title), caption=escape(sheet.caption))
        for k, column in enumerate(sheet.columns):
            table.add_column(escape(column), justify="left" if k == 0 else "right")
        for row in sheet.rows:
            table.add_row(*map(escape, row))
        console.print(table)
    for line in _failures(rows):
        console.print(line, highlight=False, markup=False)


def markdown(sheets: list[Sheet], rows: list, command: str) -> str:
    """Both tables as markdown, after the command line that measured them."""
    lines = [f"Measured with `{command}`.", ""]
    for sheet in sheets:
        lines += [f"### {sheet.title}", "", f"| {' | '.join(sheet.columns)} |",
                  f"|{'|'.join(['---'] + ['---:'] * (len(sheet.columns) - 1))}|",
                  *(f"| {' | '.join(row)} |" for row in sheet.rows), "", sheet.caption, ""]
    if failures := _failures(rows):
        lines += ["Failed or not scored:", "", *(f"- {line}" for line in failures), ""]
    return "\n".join(lines)


# --- the settings --------------------------------------------------------------------------


def _settings(args: argparse.Namespace) -> str:
    return (f"method {args.method}, {args.seeds} seed{'s' if args.seeds > 1 else ''}, budget {args.budget:,} env "
            f"steps per RL attempt, {args.eval_episodes} evaluation episodes, "
            + ("" if args.action_models else "no action models, ") + f"kb-agent {version()}")


def _settings_json(args: argparse.Namespace) -> dict:
    return {"method": args.method, "seeds": args.seeds, "budget": budget_of(args),
            "eval_episodes": args.eval_episodes, "worlds": args.world, "novelties": args.novelty,
            "out": args.out, "version": version()}


def command_line(args: argparse.Namespace) -> str:
    """The command that gives these tables again: every setting that decides a number, written out."""
    parts = ["kb-agent", "bench", "suite"]
    for world in args.world or ():
        parts += ["--world", world]
    for name in args.novelty or ():
        parts += ["--novelty", name]
    parts += ["--seeds", str(args.seeds), "--method", args.method, "--budget", str(args.budget),
              "--episode-steps", str(args.episode_steps), "--eval-episodes", str(args.eval_episodes)]
    parts += [] if args.action_models else ["--no-action-models"]
    return shlex.join([*parts, "--out", args.out])

