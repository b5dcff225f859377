"""`kb-agent inspect`: how a KB grew: operators with provenance, slots, stage by stage diffs.

Give a domain folder (e.g. ``runs/demo/knowledge/01_axe_to_break``) or a run directory (every
stage's KB in turn). ``--graph`` also draws each KB as a graph of what its operators need and
give, with what the stage added or disabled highlighted (``graph.png`` in each folder; the
HTML report shows them).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from kb_agent.errors import SourceError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("path", help="a domain folder, or a run directory with knowledge/")
    parser.add_argument("--graph", action="store_true",
                        help="draw each KB's graph to graph.png in its folder (what a stage added or disabled highlighted)")


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from kb_agent.pddl import read_dir

    path = Path(args.path)
    folders = sorted((path / "knowledge").iterdir()) if (path / "knowledge").is_dir() else [path]
    folders = [f for f in folders if (f / "domain.pddl").is_file()]
    if not folders:
        raise SourceError("no domain.pddl here, nor a knowledge/ folder of a run", file=str(path))
    console = Console(width=max(Console().width, 120))
    previous = None
    for folder in folders:
        kb = read_dir(folder)
        table = Table(title=f"{folder.name}: operators")
        for column in ("operator", "provenance", "status", "support", "success", "executor"):
            table.add_column(column)
        for op in kb.operators.values():
            meta = op.meta
            by = [o.name for o in kb.operators.values() if o.meta.supersedes == op.name]
            status = (("enabled, but " + ", ".join(by) + " where scoped") if op.enabled and by else "enabled"
                      if op.enabled else "disabled (superseded)" if by else "disabled")
            if not op.enabled and meta.retired:  # why: the novelty that retired it, and its new version
                status += f", retired by {meta.retired}" + (f" for {meta.successor}" if meta.successor else "")
            table.add_row(op.name, str(op.provenance), status, _text(meta.support), _text(meta.success_rate),
                          meta.executor or (f"action {meta.action!r}" if meta.action else "scripted"))
        console.print(table)
        slots = ", ".join(f"{s.kind}[{s.index}]={s.name}" for s in kb.slots.filled) or "-"
        console.print(f"placeholder slots filled: {slots}")
        if previous is not None:
            console.print(f"changes since {previous[0]}:\n{previous[1].diff(kb)}")
        previous = (folder.name, kb)
        console.print()
    if args.graph:
        from kb_agent.experiments.knowledge_graph import draw_stages

        for drawn in draw_stages(folders):
            console.print(f"graph: {drawn}")
    return 0


def _text(value) -> str:
    return "-" if value is None else f"{value:.2f}" if isinstance(value, float) else str(value)
