"""Reports of runs: plots as PNG and one HTML page (the terminal's table: :mod:`summary`).

The page is self-contained: its plots, each stage's KB graph and episode GIF are in it as
``data:`` URIs, so it writes one file, the one named, and nothing beside it or in the runs.

Plots: the learning curve (windowed success rate against env steps) of every learning
attempt, stage by stage; and the steps each method needed per stage (time-to-threshold),
side by side when several runs are given.
"""

from __future__ import annotations

import base64
import html
import io
import itertools
import json
import warnings
from pathlib import Path

from kb_agent.errors import KBAgentError
from kb_agent.experiments.probes import EPISODE_GIF, read_forgetting
from kb_agent.experiments.runner import StageResult, load_results, stage_dir
from kb_agent.experiments.stats import joined
from kb_agent.experiments.summary import backward_transfer, kept_here, learned_once, transfer_matrix

# the band around a method's median curve: the middle half of its seeds (a min-max band of
# five seeds spans 0 to 1 wherever one seed is still at 0, and hides the rest)
QUARTILES = (25, 75)
BAND = "median; band: middle half of seeds"


def _plot_curves(runs: dict[str, list[StageResult]]) -> bytes | None:
    """Per novelty, each method's learning curve over seeds: the median of the RL learners'
    windowed training success against env steps since the novelty, shaded between the seeds'
    lowest and highest (a seed's curve holds its last value once it stopped), and each seed's
    evaluation as a star where its learning ended: a stage closed by experiments has a star
    and no curve, and the star, not the training curve, says whether it was recovered."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    stages = list(dict.fromkeys(r.stage for results in runs.values() for r in results if r.index > 0))
    if not stages:
        return None
    methods = list(dict.fromkeys(results[0].method for results in runs.values() if results))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(1, len(stages), figsize=(4.2 * len(stages), 3.2), squeeze=False)
    for ax, stage in zip(axes[0], stages):
        for k, method in enumerate(methods):
            colour = colours[k % len(colours)]
            found = [r for results in runs.values() for r in results if r.method == method and r.stage == stage]
            series = [joined(r.curves) for r in found]
            series = [c for c in series if c]
            if series:
                grid = np.linspace(0, max(c[-1][0] for c in series), 200)
                ys = np.array([np.interp(grid, [x for x, _ in c], [y for _, y in c], right=c[-1][1]) for c in series])
                ax.plot(grid, np.median(ys, axis=0), color=colour, lw=1.2, label=f"{method} (n={len(series)})")
                if len(series) > 1:
                    ax.fill_between(grid, *np.percentile(ys, QUARTILES, axis=0), color=colour, alpha=0.2, lw=0)
            ax.scatter([r.env_steps for r in found], [r.eval_success for r in found], marker="*", s=60,
                       color=colour, edgecolors="black", linewidths=0.4, zorder=3,
                       label=None if series or not found else f"{method}: evaluation")
        ax.set_title(stage)
        ax.set_xlabel("env steps since the novelty")
        ax.set_xlim(left=0)
        ax.set_ylim(-0.02, 1.05)
        ax.axhline(0.99, color="grey", lw=0.6, ls="--")
    axes[0][0].set_ylabel("success (line: training, star: evaluation)")
    legend = {}
    for ax in axes[0]:
        legend.update(zip(*reversed(ax.get_legend_handles_labels())))
    if legend:
        axes[0][-1].legend(list(legend.values()), list(legend), fontsize=7, loc="lower right", title=BAND,
                           title_fontsize=7)
    return _png(fig)


def _png(fig) -> bytes:
    """A finished figure as PNG bytes (and closed)."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    data = io.BytesIO()
    fig.savefig(data, format="png", dpi=110)
    plt.close(fig)
    return data.getvalue()


def _img(data: bytes, kind: str, style: str, alt: str) -> str:
    """An ``<img>`` holding its picture, so the page needs no file beside it."""
    return (f"<img src='data:image/{kind};base64,{base64.b64encode(data).decode()}' style='{style}' "
            f"alt='{html.escape(alt)}'>")


def diagnosis_line(d: dict) -> str:
    """A diagnosis as one sentence: what failed, how, what the world said, what was new."""
    said = f" ({d['reason']})" if d.get("reason") else ""
    what = (f"({' '.join([d['operator'], *d['args']])}) failed, {(d.get('kind') or '').replace('_', ' ')}{said}"
            if d.get("operator") else "no plan")
    unknown = "; ".join(f"new {kind}: {', '.join(names)}" for kind, names in (d.get("unknown") or {}).items() if names)
    return f"diagnosis: {what}" + (f"; {unknown}" if unknown else "")


def closed_line(d: dict) -> str:
    """How a diagnosed gap was closed (``diagnoses.json``'s ``closed``), as one clause."""
    c = d.get("closed")
    if not c:
        return ""
    learned = ", ".join(c["learned"])
    if not learned:
        return f"not closed: {c['by'].upper()} used {c['steps']:,} steps without reaching the threshold"
    how = {"rl": f"by RL in {c['steps']:,} steps" + (f" (executor {c['evaluation']:.2f} greedy)"
                                                        if c.get("evaluation") is not None else ""),
           "models": f"by the planner with observed action models, after {c['steps']:,} RL steps",
           "experiments": (f"by {c['experiments']:,} experiments and planning" if c["experiments"]
                           else "by planning with what earlier experiments taught"),
           "surprise": "at once, by action models revised from the surprise"}.get(c["by"], f"by {c['by']}")
    return f"closed {how}: {learned}"


def _curriculum_series(results: list[StageResult]) -> tuple[list[tuple[int, float]], list[tuple[int, str]],
                                                             list[tuple[int, float]]]:
    """One run's success against env steps since its first novelty, stage after stage: the RL
    learner's training success while a stage is learned by RL (from 0), unknown (NaN) while a
    stage is closed without it (experiments and planning measure no success rate), then the
    stage's evaluation; where each stage began; and each stage's evaluation, where it ended."""
    points, starts, evaluations, offset = [], [], [], 0
    for r in (r for r in results if r.index > 0):
        starts.append((offset, r.stage))
        curve = [(offset + x, y) for x, y in joined(r.curves) if x < r.env_steps]
        points += [(offset, 0.0 if curve else float("nan"))] + curve
        offset += r.env_steps
        points.append((offset, r.eval_success))
        evaluations.append((offset, r.eval_success))
    return points, starts, evaluations


def _held(points: list[tuple[int, float]], grid):
    """A step function through ``points`` (each value held until the next) on ``grid``."""
    import numpy as np

    xs, ys = np.array([x for x, _ in points]), np.array([y for _, y in points])
    return ys[np.clip(np.searchsorted(xs, grid, side="right") - 1, 0, None)]


def _plot_curriculum(runs: dict[str, list[StageResult]]) -> bytes | None:
    """The whole curriculum as one curve per method: the median over seeds of success against
    env steps since the first novelty (each seed's curve holds its last evaluation once it is
    done), shaded over the middle half of seeds; ticks where each seed's stages began, stars at
    each stage's evaluation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import numpy as np

    methods = list(dict.fromkeys(results[0].method for results in runs.values() if results))
    series = {m: [_curriculum_series(res) for res in runs.values() if res and res[0].method == m] for m in methods}
    ends = [pts[-1][0] for found in series.values() for pts, _, _ in found if pts]
    if not ends:
        return None
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, ax = plt.subplots(figsize=(9.5, 3.2))
    grid = np.unique(np.concatenate([np.linspace(0, max(ends), 400), np.geomspace(1, max(ends) + 1, 400) - 1]))
    for k, method in enumerate(methods):
        colour = colours[k % len(colours)]
        found = [run for run in series[method] if run[0]]
        if not found:  # no stage after the first: nothing to draw (the legend says so by its absence)
            continue
        ys = np.array([_held(pts, grid) for pts, _, _ in found])
        with warnings.catch_warnings():  # a grid point no seed measured stays unknown
            warnings.simplefilter("ignore", RuntimeWarning)
            ax.step(grid, np.nanmedian(ys, axis=0), where="post", color=colour, lw=1.2,
                    label=f"{method} (n={len(found)})")
            if len(found) > 1:
                ax.fill_between(grid, *np.nanpercentile(ys, QUARTILES, axis=0), step="post", color=colour,
                                alpha=0.2, lw=0)
        for _, starts, evaluations in found:
            for x, _ in starts[1:]:
                ax.axvline(x, ymin=0, ymax=0.04, color=colour, lw=0.8)
            ax.scatter(*zip(*evaluations), marker="*", s=50, color=colour, edgecolors="black", linewidths=0.4,
                       zorder=3)
    first = next(starts for found in series.values() for _, starts, _ in found if starts)
    ax.set_title("the whole curriculum: " + " -> ".join(stage for _, stage in first), fontsize=9)
    ax.set_xscale("symlog", linthresh=100)
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x:,.0f}"))
    ax.set_xlim(0, max(ends) * 1.05)
    ax.set_ylim(-0.02, 1.05)
    ax.axhline(0.99, color="grey", lw=0.6, ls="--")
    ax.set_xlabel("env steps since the first novelty (ticks: where each seed's next stage began)")
    ax.set_ylabel("success (line: training, star: evaluation)")
    ax.legend(fontsize=7, loc="lower right", title=BAND, title_fontsize=7)
    return _png(fig)


def _plot_steps(runs: dict[str, list[StageResult]]) -> bytes | None:
    """Env steps to recover per novelty: one column of points per method (one point per seed,
    hollow where the stage was not recovered), the median marked, on a log scale (experiments
    take tens of steps, RL thousands)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stages = list(dict.fromkeys(r.stage for results in runs.values() for r in results if r.index > 0))
    if not stages:
        return None
    methods = list(dict.fromkeys(results[0].method for results in runs.values() if results))
    fig, ax = plt.subplots(figsize=(max(4.0, 2.0 + 1.4 * len(stages) * max(1, len(methods)) / 2), 3.4))
    width = 0.8 / max(1, len(methods))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, method in enumerate(methods):
        colour = colours[k % len(colours)]
        for i, stage in enumerate(stages):
            found = [r for results in runs.values() for r in results if r.method == method and r.stage == stage]
            if not found:
                continue
            x = i + (k - (len(methods) - 1) / 2) * width
            jitter = [x + width * 0.25 * ((j % 5) - 2) / 2 for j in range(len(found))]
            ax.scatter([jx for jx, r in zip(jitter, found) if r.recovered],
                       [max(1, r.env_steps) for r in found if r.recovered], color=colour, s=18,
                       label=method if i == 0 else None)
            ax.scatter([jx for jx, r in zip(jitter, found) if not r.recovered],
                       [max(1, r.env_steps) for r in found if not r.recovered], facecolors="none",
                       edgecolors=colour, s=18)
            median = sorted(r.env_steps for r in found)[len(found) // 2]
            ax.hlines(max(1, median), x - width * 0.4, x + width * 0.4, color=colour, lw=1.5)
    ax.set_xticks(range(len(stages)), stages, rotation=20 if len(stages) > 4 else 0, fontsize=8)
    ax.set_yscale("log")
    low, high = ax.get_ylim()
    ax.set_ylim(low, high * 6)  # room above the points for the legend
    ax.set_ylabel("env steps after the novelty")
    ax.set_title("one point per seed; hollow: not recovered; bar: median", fontsize=8)
    ax.legend(fontsize=7)
    return _png(fig)


def _graphs(folders: list[Path]) -> dict[Path, bytes]:
    """Each stage's KB graph as PNG: its ``graph.png`` (``kb-agent inspect RUN_DIR --graph``),
    or drawn for the page where there is none (into a temporary folder, not the run's)."""
    import tempfile

    from kb_agent.experiments.knowledge_graph import draw_knowledge
    from kb_agent.pddl import read_dir

    graphs, previous = {}, None
    with tempfile.TemporaryDirectory() as scratch:
        for k, folder in enumerate(f for f in folders if (f / "domain.pddl").is_file()):
            kb = read_dir(folder)
            path = folder / "graph.png"
            if not path.is_file():
                path = draw_knowledge(kb, Path(scratch) / f"{k}.png", previous, folder.name)
            graphs[folder], previous = path.read_bytes(), kb
    return graphs


def write_report(run_dirs: list[Path], out: Path) -> Path:
    """One self-contained HTML page for one or several run directories, written to ``out``
    (and nowhere else); a file it cannot write is a KBAgentError naming it."""
    runs = {run_dir.name: load_results(run_dir) for run_dir in map(Path, run_dirs)}
    # learning curves only where RL learned: a stage closed by experiments has no curve to draw,
    # only its env steps (the steps plot) and its evaluation (the table)
    learned_by_rl = any(joined(r.curves) for results in runs.values() for r in results)
    plots = [*((_plot_curves(runs), _plot_curriculum(runs)) if learned_by_rl else ()), _plot_steps(runs)]
    parts = ["<html><head><meta charset='utf-8'><title>kb-agent report</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}"
             "td,th{padding:2px 8px;border-bottom:1px solid #ddd}pre{background:#f6f6f6;padding:8px;"
             "white-space:pre-wrap}p.closed{margin-left:2em}</style></head><body><h1>kb-agent report</h1>"]
    parts += [_img(plot, "png", "max-width:100%", "plot") for plot in plots if plot]
    for name, results in runs.items():
        run_dir = next(Path(d) for d in run_dirs if Path(d).name == name)
        forgetting = read_forgetting(run_dir)
        parts.append(f"<h2>{html.escape(name)}</h2>{_settings(run_dir)}<table><tr><th>stage</th><th>novelties</th><th>jump-start</th>"
                     "<th>env steps</th><th>of them RL</th><th>recovered</th><th>eval success</th>"
                     "<th title='the KB the curriculum ended with, learning off, back in this stage&#39;s world'>"
                     "final KB here</th><th>operators</th><th>learned</th></tr>")
        for r in results:
            jump = "-" if r.jump_start is None else f"{r.jump_start:.2f}"
            parts.append(f"<tr><td>{r.stage}</td><td>{', '.join(r.novelties) or '-'}</td><td>{jump}</td>"
                         f"<td>{r.env_steps:,}</td><td>{r.learning_steps:,}</td><td>{'yes' if r.recovered else 'no'}</td>"
                         f"<td>{r.eval_success:.2f} ({r.eval_episodes})</td><td>{kept_here(r, forgetting)}</td>"
                         f"<td>{r.operators}</td><td>{html.escape(learned_once(r))}</td></tr>")
        parts.append("</table><p>final KB here: the KB the curriculum ended with, learning off, on this stage's "
                     "evaluation maps (backward transfer; the last stage is its own world)</p>")
        parts.append(_transfer_table(results, forgetting) + "<h3>knowledge growth</h3>")
        graphs = _graphs([stage_dir(run_dir, r.index, r.stage) for r in results])
        for r in results:
            parts.append(f"<h4>{r.index:02d} {html.escape(r.stage)}</h4><pre>{html.escape(r.diff)}</pre>")
            folder = stage_dir(run_dir, r.index, r.stage)
            if folder in graphs:
                parts.append(_img(graphs[folder], "png", "max-width:100%", f"{folder.name}/graph.png"))
            if (folder / EPISODE_GIF).is_file():
                parts.append(_img((folder / EPISODE_GIF).read_bytes(), "gif", "width:360px",
                                  f"{folder.name}/{EPISODE_GIF}"))
            diagnoses, shown = folder / "diagnoses.json", set()
            said = []  # ((the diagnosis, how it was closed), the PDDL it learned not shown above)
            for d in json.loads(diagnoses.read_text()) if diagnoses.is_file() else []:
                learned = d.get("closed", {}).get("learned", {})
                said.append(((diagnosis_line(d), closed_line(d)), [t for n, t in learned.items() if n not in shown]))
                shown |= set(learned)
            # the same failure closed the same way again (a rule refined by a second surprise): one line, counted
            for (diagnosed, closed), group in itertools.groupby(said, key=lambda entry: entry[0]):
                group = list(group)
                again = f" ({len(group)} times)" if len(group) > 1 else ""
                parts.append(f"<p>{html.escape(diagnosed)}{again}</p>")
                if closed:
                    parts.append(f"<p class='closed'>&rarr; {html.escape(closed)}</p>")
                parts += [f"<pre>{html.escape(text)}</pre>" for _, fresh in group for text in fresh]
        if results:
            final = stage_dir(run_dir, results[-1].index, results[-1].stage) / "domain.pddl"
            if final.is_file():
                parts.append(f"<h3>final domain</h3><pre>{html.escape(final.read_text())}</pre>")
    parts.append("</body></html>")
    _write(out, "\n".join(parts))
    return out


def _transfer_table(results: list[StageResult], forgetting: dict[str, float] | None) -> str:
    """Each stage's KB (a row) in each stage's world (a column), as measured, each cell shaded
    from red (0) to green (1); with the backward transfer under it."""
    if len(results) < 2:
        return ""
    matrix = transfer_matrix(results, forgetting)

    def cell(value: float | None) -> str:
        if value is None:
            return "<td style='color:#999;text-align:center'>·</td>"
        hue = 120 * max(0.0, min(1.0, value))  # 0: red, 120: green
        return f"<td style='background:hsl({hue:.0f},60%,80%);text-align:center'>{value:.2f}</td>"

    head = "".join(f"<th>{r.index:02d} {html.escape(r.stage)}</th>" for r in results)
    rows = "".join(f"<tr><th style='text-align:left'>after {r.index:02d} {html.escape(r.stage)}</th>"
                   + "".join(cell(v) for v in row) + "</tr>" for r, row in zip(results, matrix))
    bwt = backward_transfer(results, forgetting)
    said = "" if bwt is None else f" Backward transfer {bwt:+.2f} (the last row less the diagonal, averaged: 0 is nothing forgotten)."
    return ("<h3>each stage's KB in each world</h3><table class='transfer'><tr><th>KB \\ world</th>" + head + "</tr>"
            + rows + "</table><p>Success, learning off. Diagonal: each stage's own evaluation; right of it: the next "
            "stage's jump-start (it began with this KB); last row: the final KB back in each earlier world; "
            "· not measured." + said + "</p>")


def _settings(run_dir: Path) -> str:
    """The run's settings (its config.json) as one paragraph: the curriculum, the method, the
    seed, the budget, the evaluation and the planner, with the kb-agent that reports it."""
    from kb_agent import version

    path = run_dir / "config.json"
    if not path.is_file():
        return ""
    saved = json.loads(path.read_text())
    config, curriculum = saved.get("config", {}), saved.get("curriculum", {})
    stages = [f"-{s['remove']}" if s.get("remove") else (s.get("novelty") or "initial")
              for s in curriculum.get("stages", [])]
    budget = ", ".join(f"{k} {v}" for k, v in config.get("budget", {}).items())
    fields = [("domain", curriculum.get("domain")), ("stages", " → ".join(stages)), ("method", config.get("method")),
              ("seed", config.get("seed")), ("budget", budget or "default"),
              ("evaluation", f"{config.get('eval_episodes')} episodes, learning off"),
              ("planner", f"{config.get('engine')}, {config.get('planner_timeout')} s timeout"),
              ("report by", f"kb-agent {version()}")]
    return ("<p class='settings'>" + "; ".join(f"<b>{k}</b> {html.escape(str(v))}" for k, v in fields if v is not None)
            + "</p>")


def _write(out: Path, text: str) -> None:
    """The page to ``out`` in place (``out`` may be a device or a pipe, so no temporary file
    is renamed over it); a full disk or a refused folder is one line naming the path."""
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text, encoding="utf-8")
    except OSError as err:
        raise KBAgentError(f"{err.filename or out}: cannot write the report: {err.strerror or err}") from None
