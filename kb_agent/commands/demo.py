"""`kb-agent demo`: a short novelty curriculum on a built-in domain (by default the shipped
paper curriculum, :data:`kb_agent.resources.DEFAULT_CURRICULUM`).

The agent plans the task, meets the first novelty, diagnoses the failed operator, learns
what it lacks (by experiments and action models, or an executor with HER + transfer),
writes it back into its PDDL domain and finishes the task, novelty after novelty; then it
prints how its knowledge grew and writes a report.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.agent.methods import DEFAULT_METHOD, METHODS
from kb_agent.commands._args import (add_budget_arguments, add_engine_argument, add_novelty_argument,
                                     add_output_arguments, at_least, budget_of, reporter_of)

def add_arguments(parser: argparse.ArgumentParser) -> None:
    from kb_agent.experiments.curriculum import default_curriculum

    shipped = default_curriculum()
    add_novelty_argument(parser, f"novelties to inject, in order, in {shipped.domain} "
                                 f"(default: {' '.join(shipped.novelties())})")
    parser.add_argument("--method", default=DEFAULT_METHOD, choices=sorted(METHODS),
                        help="how the agent closes a gap (see docs/cli.md)")
    add_budget_arguments(parser)
    add_engine_argument(parser)
    parser.add_argument("--eval-episodes", type=at_least(1), default=20,
                        help="evaluation episodes after each stage, learning off")
    parser.add_argument("--run-dir", default="runs/demo", help="where the run is kept")
    parser.add_argument("--fresh", action="store_true", help="start over instead of resuming runs/demo")
    add_output_arguments(parser)


def run(args: argparse.Namespace) -> int:
    import shutil

    from kb_agent.experiments.curriculum import default_curriculum, from_novelties
    from kb_agent.experiments.probes import read_forgetting
    from kb_agent.experiments.report import write_report
    from kb_agent.experiments.summary import print_summary
    from kb_agent.experiments.runner import RunConfig, run_curriculum
    from kb_agent.terminal import console

    from kb_agent.experiments.rundir import RunLock

    run_dir = Path(args.run_dir)
    if args.fresh and run_dir.is_dir():
        with RunLock(run_dir):  # not under a run another process is writing
            shutil.rmtree(run_dir)
    shipped = default_curriculum()
    curriculum = from_novelties(shipped.domain, args.novelty or shipped.novelties(), episodes=3)
    config = RunConfig(method=args.method, eval_episodes=args.eval_episodes, budget=budget_of(args),
                       engine=args.engine)
    results = run_curriculum(curriculum, config, run_dir, reporter=reporter_of(args), resume=True)
    print()
    print_summary(results, read_forgetting(run_dir))
    out = console(highlight=False)  # the terminal's width (a long list of names wraps), a pipe's none
    for r in results[1:]:
        out.print(f"\nknowledge added by {r.stage}:\n{r.diff}", markup=False)
    from kb_agent.experiments.knowledge_graph import draw_stages
    from kb_agent.experiments.runner import stage_dir

    draw_stages([stage_dir(run_dir, r.index, r.stage) for r in results])  # each stage's KB, for the report
    report = write_report([run_dir], run_dir / "report.html")
    print(f"\nthe KB after each stage: {run_dir / 'knowledge'}\nreport: {report}")
    return 0 if all(r.recovered for r in results) else 1
