"""`kb-agent bench score RUN_DIR ...`: the operators each novelty stage learned, scored
against the world rules the novelty adds or changes (precision and recall of preconditions
and effects; see :mod:`kb_agent.experiments.scoring` for what is and is not scored)."""

from __future__ import annotations

import argparse

from kb_agent.commands.bench._json import add_json_argument, print_json

CAPTION = ("P: share of the matched operators' literals true of their rules (side effects and implied "
           "preconditions count as true); R: share of the rules' required literals some matched operator has; "
           "a rule with no operator counts fully against R; *: an earlier novelty's operator revised in the stage")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run_dirs", nargs="+", metavar="RUN_DIR",
                        help="run directories (kb-agent run --run-dir, or one of kb-agent bench agent --out)")
    add_json_argument(parser)


def run(args: argparse.Namespace) -> int:
    from kb_agent.experiments.scoring import score_run
    from kb_agent.terminal import console as terminal_console

    scored = [(path, score_run(path)) for path in args.run_dirs]  # every directory checked before printing
    if args.json:
        print_json({"runs": [{"run_dir": path, "stages": [as_json(s) for s in scores]} for path, scores in scored]})
        return 0
    console = terminal_console()
    for path, scores in scored:
        console.print(_table(path, scores))
        for line in _details(scores):
            console.print(line, highlight=False, markup=False)
        console.print()
    return 0


def _table(path: str, scores: list):
    from rich.table import Table

    table = Table(title=f"{path}: learned operators vs the world rules each novelty adds or changes", caption=CAPTION)
    for column in ("stage", "truth rules", "matched operators", "pre P", "pre R", "eff P", "eff R",
                   "unmatched rules", "not scored"):
        ratio = column.endswith((" P", " R"))
        table.add_column(column, justify="right" if ratio else "left", no_wrap=ratio, overflow="fold")
    for s in scores:
        name = lambda op: f"{op}*" if op in s.revised else op  # noqa: E731
        matched = "\n".join(f"{rule}: {', '.join(map(name, ops))}" for rule, ops in s.matched.items() if ops) or "-"
        table.add_row(s.stage, "\n".join(s.rules), matched, str(s.pre_precision), str(s.pre_recall),
                      str(s.eff_precision), str(s.eff_recall), "\n".join(s.unmatched_rules) or "-",
                      "\n".join(s.unscored) or "-")
    return table


def as_json(score) -> dict:
    """A stage's score as the table and its lines show it: ratios as ``[hits, total]``, each
    untrue, missing and gap literal as an object."""
    from kb_agent.experiments.suite import RATIOS

    def literals(found: tuple, who: str) -> list[dict]:
        return [{who: name, "part": part, "literal": literal} for name, part, literal in found]

    return {"stage": score.stage, "rules": list(score.rules),
            "matched": {rule: list(ops) for rule, ops in score.matched.items()},
            **{name: [getattr(score, name).hits, getattr(score, name).total] for name in RATIOS},
            "unmatched_rules": list(score.unmatched_rules), "unscored": list(score.unscored),
            "revised": list(score.revised), "untrue": literals(score.untrue, "operator"),
            "missing": literals(score.missing, "rule"), "gaps": literals(score.gaps, "operator")}


def _details(scores: list) -> list[str]:
    """What lowered the scores: each untrue literal by operator, each missing one by rule."""
    lines = []
    for s in scores:
        lines += [f"{s.stage}: {op} has untrue {part[:-1]} {literal}" for op, part, literal in s.untrue]
        lines += [f"{s.stage}: {rule} lacks {part[:-1]} {literal}" for rule, part, literal in s.missing
                  if rule not in s.unmatched_rules]  # an unmatched rule lacks everything: named in the table
        lines += [f"{s.stage}: {op} lacks {part[:-1]} {literal} (another operator of its rule has it)"
                  for op, part, literal in s.gaps]
    return lines
