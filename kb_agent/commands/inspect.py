"""`kb-agent inspect`: how a KB grew: operators with provenance, slots, stage by stage diffs.

Give a domain folder (a shipped domain's name, or a stage's, e.g. ``runs/demo/knowledge/01_<stage>``)
or a run directory (every stage's KB in turn; its ``knowledge/`` folder itself works too).
``--graph`` also draws each KB as a graph of what its operators need and give, with what the
stage added or disabled highlighted (``graph.png`` in each folder; the HTML report shows
them). ``--json`` prints one JSON document instead of the tables.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from kb_agent.errors import SourceError

STAGE = re.compile(r"\d+_.+")  # a stage's knowledge folder: NN_<stage>


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("path", help="a domain folder or a shipped domain's name, or a run directory with knowledge/")
    parser.add_argument("--graph", action="store_true",
                        help="draw each KB's graph to graph.png in its folder (what a stage added or disabled highlighted)")
    parser.add_argument("--json", action="store_true", help="print each KB's operators, slots and diff as one JSON document")


def stage_folders(path: Path) -> tuple[list[Path], list[tuple[str, str]]]:
    """The KB folders to show, in stage order, and every other entry of a run's ``knowledge/``
    with why it is not shown. ``path`` is a domain folder, a run directory or its ``knowledge/``."""
    if (path / "domain.pddl").is_file():
        return [path], []
    knowledge = path / "knowledge" if (path / "knowledge").is_dir() else path
    entries = sorted(knowledge.iterdir()) if knowledge.is_dir() else []
    if knowledge == path and not any(STAGE.fullmatch(entry.name) for entry in entries):
        entries = []  # neither a run nor its knowledge/: its files are not stages to account for
    shown, skipped = [], []
    for entry in entries:
        if not STAGE.fullmatch(entry.name) or not entry.is_dir():
            why = "not a stage folder (NN_<stage>)"
        elif entry.name.endswith(".tmp"):
            why = "a stage being written, or left half-written by a kill"
        elif not (entry / "domain.pddl").is_file():
            why = "no domain.pddl in it"
        else:
            shown.append(entry)
            continue
        skipped.append((entry.name, why))
    if not shown:
        raise SourceError("no domain.pddl here, nor a knowledge/ folder of a run with a stage in it"
                          + (f" ({', '.join(f'{name}: {why}' for name, why in skipped)})" if skipped else ""),
                          file=str(path))
    shown.sort(key=lambda folder: int(folder.name.split("_", 1)[0]))
    return shown, skipped


def run(args: argparse.Namespace) -> int:
    from kb_agent.pddl import read_dir
    from kb_agent.resources import domain_dir

    path = Path(args.path)
    if not path.exists():
        path = domain_dir(path)  # a shipped domain's name; else one line naming the shipped ones
    folders, skipped = stage_folders(path)
    stages, previous = [], None
    for folder in folders:
        kb = read_dir(folder)
        stages.append(_stage(folder, kb, previous))
        previous = kb
    graphs = []
    if args.graph:
        from kb_agent.experiments.knowledge_graph import draw_stages

        graphs = [str(drawn) for drawn in draw_stages(folders)]
    if args.json:
        print(json.dumps({"stages": stages, "skipped": [{"folder": n, "why": w} for n, w in skipped],
                          "graphs": graphs}, indent=2))
        return 0
    _print(stages, skipped, graphs)
    return 0


def _stage(folder: Path, kb, previous) -> dict:
    """One KB as inspect shows it: its operators, the slots filled, and the diff from the KB before."""
    operators = []
    for op in kb.operators.values():
        meta = op.meta
        by = [o.name for o in kb.operators.values() if o.meta.supersedes == op.name]
        status = (("enabled, but " + ", ".join(by) + " where scoped") if op.enabled and by else "enabled"
                  if op.enabled else "disabled (superseded)" if by else "disabled")
        if not op.enabled and meta.retired:  # why: the novelty that retired it, and its new version
            status += f", retired by {meta.retired}" + (f" for {meta.successor}" if meta.successor else "")
        operators.append({"operator": op.name, "provenance": str(op.provenance), "status": status,
                          "support": meta.support, "success": meta.success_rate,
                          "executor": meta.executor or (f"action {meta.action!r}" if meta.action else "scripted")})
    return {"folder": str(folder), "name": folder.name, "operators": operators,
            "slots": [f"{s.kind}[{s.index}]={s.name}" for s in kb.slots.filled],
            "changes": None if previous is None else str(previous.diff(kb))}


def _print(stages: list[dict], skipped: list[tuple[str, str]], graphs: list[str]) -> None:
    from rich.table import Table

    from kb_agent.terminal import console as terminal_console

    console = terminal_console()
    for name, why in skipped:
        print(f"inspect: not shown: {name}: {why}", file=sys.stderr)
    for k, stage in enumerate(stages):
        table = Table(title=f"{stage['name']}: operators")
        for column in ("operator", "provenance", "status", "support", "success", "executor"):
            table.add_column(column)
        for op in stage["operators"]:
            table.add_row(op["operator"], op["provenance"], op["status"], _text(op["support"]), _text(op["success"]),
                          op["executor"])
        console.print(table)
        console.print(f"placeholder slots filled: {', '.join(stage['slots']) or '-'}")
        if stage["changes"] is not None:
            console.print(f"changes since {stages[k - 1]['name']}:\n{stage['changes']}")
        console.print()
    for drawn in graphs:
        console.print(f"graph: {drawn}")


def _text(value) -> str:
    return "-" if value is None else f"{value:.2f}" if isinstance(value, float) else str(value)
