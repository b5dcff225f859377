"""Reports of runs: a table in the terminal, plots as PNG, one HTML page.

Plots: the learning curve (windowed success rate against env steps) of every learning
attempt, stage by stage; and the steps each method needed per stage (time-to-threshold),
side by side when several runs are given.
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

from kb_agent.experiments.runner import StageResult, load_results, stage_dir


def print_summary(results: list[StageResult]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title="knowledge growth, stage by stage")
    for column in ("stage", "method", "jump-start", "env steps", "of them RL", "recovered", "eval success", "operators",
                   "learned", "time"):
        table.add_column(column)
    for r in results:
        jump = "-" if r.jump_start is None else f"{r.jump_start:.2f}"
        table.add_row(r.stage, r.method, jump, f"{r.env_steps:,}", f"{r.learning_steps:,}", "yes" if r.recovered else "NO",
                      f"{r.eval_success:.2f} / {r.eval_episodes}", str(r.operators),
                      _learned(r), f"{r.wall_time:.0f} s")
    Console(width=max(Console().width, 120)).print(table)


def _learned(r: StageResult) -> str:
    """The operators a stage learned, each once (one refined later is learned again)."""
    return ", ".join(dict.fromkeys(r.learned)) or "-"


def _plot_curves(runs: dict[str, list[StageResult]], path: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stages = sorted({r.stage for results in runs.values() for r in results if any(r.curves)},
                    key=lambda s: min(r.index for res in runs.values() for r in res if r.stage == s))
    if not stages:
        return None
    fig, axes = plt.subplots(1, len(stages), figsize=(4.2 * len(stages), 3.2), squeeze=False)
    for ax, stage in zip(axes[0], stages):
        for name, results in runs.items():
            for r in results:
                if r.stage != stage:
                    continue
                offset = 0
                for curve in r.curves:
                    if curve:
                        ax.plot([offset + s for s, _ in curve], [v for _, v in curve], label=name)
                        offset += curve[-1][0]
        ax.set_title(stage)
        ax.set_xlabel("env steps")
        ax.set_ylim(-0.02, 1.02)
        ax.axhline(0.99, color="grey", lw=0.6, ls="--")
    axes[0][0].set_ylabel("success rate (last 100 episodes)")
    if axes[0][-1].get_legend_handles_labels()[0]:  # no curve at all when experiments closed every gap
        axes[0][-1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _plot_steps(runs: dict[str, list[StageResult]], path: Path) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stages = [r.stage for r in max(runs.values(), key=len) if r.index > 0]  # every novelty, RL or not
    if not stages:
        return None
    fig, ax = plt.subplots(figsize=(1.6 + 1.3 * len(stages) * max(1, len(runs)) / 2, 3.2))
    width = 0.8 / max(1, len(runs))
    for k, (name, results) in enumerate(runs.items()):
        by_stage = {r.stage: r for r in results}
        xs = [i + k * width for i in range(len(stages))]
        heights = [by_stage[s].env_steps if s in by_stage else 0 for s in stages]
        bars = ax.bar(xs, heights, width, label=name)
        for bar, s in zip(bars, stages):
            if s in by_stage and not by_stage[s].recovered:
                bar.set_hatch("//")
    ax.set_xticks([i + width * (len(runs) - 1) / 2 for i in range(len(stages))], stages)
    ax.set_ylabel("env steps after the novelty")
    ax.set_title("hatched: not recovered", fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_report(run_dirs: list[Path], out: Path) -> Path:
    """One HTML page (with PNG plots beside it) for one or several run directories."""
    runs = {run_dir.name: load_results(run_dir) for run_dir in map(Path, run_dirs)}
    out.parent.mkdir(parents=True, exist_ok=True)
    curves = _plot_curves(runs, out.with_name("learning_curves.png"))
    steps = _plot_steps(runs, out.with_name("steps_to_threshold.png"))
    parts = ["<html><head><meta charset='utf-8'><title>kb-agent report</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
             "td,th{padding:2px 8px;border-bottom:1px solid #ddd}pre{background:#f6f6f6;padding:8px;"
             "overflow-x:auto}</style></head><body><h1>kb-agent report</h1>"]
    for image in (curves, steps):
        if image:
            parts.append(f"<img src='{image.name}' style='max-width:100%'>")
    for name, results in runs.items():
        parts.append(f"<h2>{html.escape(name)}</h2><table><tr><th>stage</th><th>novelties</th><th>jump-start</th>"
                     "<th>env steps</th><th>of them RL</th><th>recovered</th><th>eval success</th><th>operators</th>"
                     "<th>learned</th></tr>")
        for r in results:
            jump = "-" if r.jump_start is None else f"{r.jump_start:.2f}"
            parts.append(f"<tr><td>{r.stage}</td><td>{', '.join(r.novelties) or '-'}</td><td>{jump}</td>"
                         f"<td>{r.env_steps:,}</td><td>{r.learning_steps:,}</td><td>{'yes' if r.recovered else 'no'}</td>"
                         f"<td>{r.eval_success:.2f} ({r.eval_episodes})</td><td>{r.operators}</td>"
                         f"<td>{html.escape(_learned(r))}</td></tr>")
        parts.append("</table><h3>knowledge growth</h3>")
        run_dir = next(Path(d) for d in run_dirs if Path(d).name == name)
        for r in results:
            parts.append(f"<h4>{r.index:02d} {html.escape(r.stage)}</h4><pre>{html.escape(r.diff)}</pre>")
            graph = stage_dir(run_dir, r.index, r.stage) / "graph.png"  # kb-agent inspect RUN_DIR --graph
            if graph.is_file():
                parts.append(f"<img src='{html.escape(os.path.relpath(graph, out.parent))}' style='max-width:100%'>")
            diagnoses = stage_dir(run_dir, r.index, r.stage) / "diagnoses.json"
            for d in json.loads(diagnoses.read_text()) if diagnoses.is_file() else []:
                parts.append(f"<pre>diagnosis: ({html.escape(' '.join([d['operator'], *d['args']]))}) "
                             f"{d['kind']}; unknown: {html.escape(json.dumps(d['unknown']))}</pre>")
        if results:
            final = stage_dir(run_dir, results[-1].index, results[-1].stage) / "domain.pddl"
            if final.is_file():
                parts.append(f"<h3>final domain</h3><pre>{html.escape(final.read_text())}</pre>")
    parts.append("</body></html>")
    out.write_text("\n".join(parts), encoding="utf-8")
    return out
