"""`kb-agent report`: one HTML page (with PNG plots) for one or several run directories."""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.errors import SourceError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("runs", nargs="+", help="run directories (each with metrics.jsonl)")
    parser.add_argument("--out", default="report/report.html", help="the HTML file to write")


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.report import write_report

    runs, out = [Path(r) for r in args.runs], Path(args.out)
    if out.is_dir():
        raise SourceError("is a folder, expected an HTML file to write", file=str(out))
    for run_dir in runs:
        if not (run_dir / "metrics.jsonl").is_file():
            raise SourceError("not a run directory (no metrics.jsonl)", file=str(run_dir))
    print(f"report: {write_report(runs, out)}")
    return 0
