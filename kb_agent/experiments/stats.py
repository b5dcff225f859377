"""Statistics over seeds: per curriculum, stage and method, from the runs' ``metrics.jsonl``.

One seed is not evidence (the same command can take several times the env steps on one seed
that it takes on another: docs/decisions/evidence.md), so each figure is a median and a mean over seeds, each with a 95%
percentile-bootstrap confidence interval (numpy, seeded: the same runs print the same table).

Runs that did not recover never drop out silently. Env steps to recover are counted over
the runs that recovered, and the line is marked ``*`` when some did not; those are listed
beneath with the env steps they spent (a lower bound of theirs), and a run that stopped
before a stage (it failed, or is still running) is listed as having no record. Censoring
them at the budget instead would need one bound per stage, and a stage may make several
learning attempts of the budget each, so the bound would be made up. Final evaluation,
planner calls and wall time are over every run that reached the stage, recovered or not.

The success AUC is the mean task success over a stage's first H env steps since the novelty,
H the most any compared run (every method) spent there: the RL learner's windowed training
success while the stage was being learned (0 where it was not learning, e.g. during
experiments), then the stage's final evaluation. Fast recovery and safe learning both raise it.

"After the curriculum" is forgetting: the success, learning off, of the KB the whole
curriculum ended with, in that earlier stage's world (:mod:`kb_agent.experiments.probes`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from kb_agent.errors import KBAgentError
from kb_agent.experiments.curriculum import Curriculum
from kb_agent.experiments.probes import read_forgetting
from kb_agent.experiments.runner import StageResult, load_results
from kb_agent.files import read_json

RESAMPLES = 10_000
CONFIDENCE = 0.95  # of every interval the table shows


@dataclass(frozen=True)
class Estimate:
    """Median and mean of some values, each with its bootstrap confidence interval."""

    n: int
    median: float
    median_ci: tuple[float, float]
    mean: float
    mean_ci: tuple[float, float]

    def as_json(self) -> dict:
        return {"n": self.n, "median": self.median, "median_ci": list(self.median_ci), "mean": self.mean,
                "mean_ci": list(self.mean_ci)}


def bootstrap_ci(values: Iterable[float], statistic: Callable = np.mean, resamples: int = RESAMPLES,
                 confidence: float = CONFIDENCE, seed: int = 0) -> tuple[float, float]:
    """The percentile bootstrap interval of ``statistic`` (a numpy reduction taking ``axis``)."""
    data = np.asarray(list(values), dtype=float)
    if data.size == 0:
        raise ValueError("no values to bootstrap")
    draws = np.random.default_rng(seed).integers(0, data.size, size=(resamples, data.size))
    stats = statistic(data[draws], axis=1)
    tail = (1.0 - confidence) / 2
    low, high = np.quantile(stats, [tail, 1.0 - tail])
    return float(low), float(high)


def estimate(values: Iterable[float], resamples: int = RESAMPLES, seed: int = 0) -> Estimate | None:
    data = [float(v) for v in values]
    if not data:
        return None
    return Estimate(len(data), float(np.median(data)), bootstrap_ci(data, np.median, resamples, seed=seed),
                    float(np.mean(data)), bootstrap_ci(data, np.mean, resamples, seed=seed))


@dataclass
class Group:
    """One method's runs of one curriculum (and settings), at one stage."""

    title: str  # the curriculum and its settings, method and seed aside
    index: int
    stage: str
    method: str
    seeds: list[int] = field(default_factory=list)  # every run of the method, whether it got here or not
    results: dict[int, StageResult] = field(default_factory=dict)  # by seed, of the runs that did
    # by seed: success in this stage's world of the KB the whole curriculum ended with
    after_curriculum: dict[int, float] = field(default_factory=dict)

    @property
    def recovered(self) -> list[StageResult]:
        return [r for r in self.results.values() if r.recovered]

    @property
    def unrecovered(self) -> dict[int, StageResult]:
        return {seed: r for seed, r in self.results.items() if not r.recovered}

    @property
    def missing(self) -> list[int]:
        return sorted(s for s in self.seeds if s not in self.results)


def run_dirs(roots: Iterable[str | Path]) -> list[Path]:
    """The run directories (those with a config.json) at or under each of ``roots``."""
    found = []
    for root in map(Path, roots):
        if not root.is_dir():
            raise KBAgentError(f"{root}: no such sweep or run directory")
        runs = [root] if (root / "config.json").is_file() else sorted(p.parent for p in root.rglob("config.json"))
        if not runs:
            raise KBAgentError(f"{root}: no runs in it (no config.json at or under it)")
        found += runs
    return found


def collect(roots: Iterable[str | Path]) -> list[Group]:
    """Every (curriculum, stage, method) group of the runs under ``roots``, in curriculum order."""
    groups: dict[tuple, Group] = {}
    for run_dir in run_dirs(roots):
        saved = read_json(run_dir / "config.json")
        curriculum = Curriculum.model_validate(saved["curriculum"])
        config = dict(saved["config"])
        method, seed = config.pop("method"), config.pop("seed")
        title = _title(curriculum, config)
        results = {(r.index, r.stage): r for r in load_results(run_dir)}
        forgetting = read_forgetting(run_dir) or {}
        for index, stage in enumerate(curriculum.stages):
            group = groups.setdefault((title, index, method), Group(title, index, stage.label, method))
            group.seeds.append(seed)
            if (index, stage.label) in results:
                group.results[seed] = results[(index, stage.label)]
            if f"{index:02d}_{stage.label}" in forgetting:
                group.after_curriculum[seed] = forgetting[f"{index:02d}_{stage.label}"]
    return list(groups.values())


def _title(curriculum: Curriculum, config: dict) -> str:
    stages = " -> ".join(s.label for s in curriculum.stages)
    budget = ", ".join(f"{k} {v}" for k, v in config.pop("budget").items()) or "defaults"
    rest = ", ".join(f"{k} {v}" for k, v in config.items())
    return f"{Path(curriculum.domain).name}: {stages}\n  budget: {budget}\n  run: {rest}"


class Metric(NamedTuple):
    """A figure of the table: its name there, the value of a stage result it is taken of (None:
    not measured, e.g. a run from before the metric existed), formats of its median and mean."""

    label: str
    value: Callable[[StageResult], float | None]
    median_format: str
    mean_format: str


RECOVER = "env_steps_to_recover"  # over the runs that recovered; the others over every run at the stage
METRICS: dict[str, Metric] = {  # by key in the JSON document
    RECOVER: Metric("env steps to recover", lambda r: r.env_steps, "{:,.0f}", "{:,.1f}"),
    "jump_start": Metric("jump-start", lambda r: r.jump_start, "{:.2f}", "{:.2f}"),  # success before learning
    "final_evaluation": Metric("final evaluation", lambda r: r.eval_success, "{:.2f}", "{:.2f}"),
    "planner_calls": Metric("planner calls", lambda r: r.planner_calls, "{:,.0f}", "{:,.1f}"),
    "wall_time": Metric("wall time (s)", lambda r: r.wall_time, "{:,.1f}", "{:,.1f}"),
}


def joined(curves: list[list[tuple[int, float]]]) -> list[tuple[int, float]]:
    """A stage's learning attempts one after the other, in env steps since the first began."""
    out, offset = [], 0
    for curve in curves:
        if curve:
            out += [(offset + x, y) for x, y in curve]
            offset += curve[-1][0]
    return out


def success_auc(result: StageResult, horizon: int) -> float:
    """Mean success over env steps 0 .. ``horizon`` since the novelty (module docstring)."""
    if horizon <= 0:
        return float(result.eval_success)
    grid = np.arange(horizon) + 0.5
    curve = joined(result.curves)
    xs = np.array([0.0] + [x for x, _ in curve])
    ys = np.array([0.0] + [y for _, y in curve])
    success = ys[np.searchsorted(xs, grid, side="right") - 1]  # each window's rate holds until the next
    return float(np.where(grid < result.env_steps, success, result.eval_success).mean())


@dataclass(frozen=True)
class MethodFigures:
    """One group's lines of the table: each metric's estimate over the runs it is taken over."""

    group: Group
    estimates: dict[str, Estimate | None]  # by METRICS key, then "success_auc"; None: no run measured it
    after_curriculum: Estimate | None  # None: not probed (the last stage, or the probes were off)

    def as_json(self) -> dict:
        g = self.group
        return {"method": g.method, "seeds": sorted(g.seeds), "recovered": len(g.recovered),
                "metrics": {key: found and found.as_json() for key, found in self.estimates.items()},
                "after_curriculum": self.after_curriculum and self.after_curriculum.as_json(),
                "not_recovered": [{"seed": seed, "env_steps": r.env_steps, "eval_success": r.eval_success}
                                  for seed, r in sorted(g.unrecovered.items())],
                "no_record": g.missing}


@dataclass(frozen=True)
class StageFigures:
    """A section of the table: one stage of one curriculum, a MethodFigures per method."""

    title: str  # the curriculum and its settings, method and seed aside
    index: int
    stage: str
    horizon: int  # the success AUC's H: the most env steps any compared run spent in the stage
    methods: tuple[MethodFigures, ...]

    def as_json(self) -> dict:
        return {"curriculum": self.title, "index": self.index, "stage": self.stage, "success_auc_horizon": self.horizon,
                "methods": [m.as_json() for m in self.methods]}


def figures(groups: list[Group], resamples: int = RESAMPLES, seed: int = 0) -> list[StageFigures]:
    """The groups' figures, a StageFigures per curriculum and stage, in curriculum order."""
    found = []
    for title in dict.fromkeys(g.title for g in groups):
        for index in sorted({g.index for g in groups if g.title == title}):
            block = [g for g in groups if g.title == title and g.index == index]
            horizon = max((r.env_steps for g in block for r in g.results.values()), default=0)
            found.append(StageFigures(title, index, block[0].stage, horizon,
                                      tuple(_method_figures(g, resamples, seed, horizon) for g in block)))
    return found


def _method_figures(group: Group, resamples: int, seed: int, horizon: int) -> MethodFigures:
    estimates = {}
    for key, metric in _metrics(horizon).items():
        over = group.recovered if key == RECOVER else list(group.results.values())
        values = [v for v in map(metric.value, over) if v is not None]
        estimates[key] = estimate(values, resamples, seed)
    return MethodFigures(group, estimates, estimate(group.after_curriculum.values(), resamples, seed))


def _metrics(horizon: int) -> dict[str, Metric]:
    """METRICS, then the success AUC over the stage's first ``horizon`` env steps."""
    auc = Metric(f"success AUC ({horizon:,})", lambda r: success_auc(r, horizon), "{:.2f}", "{:.2f}")
    return {**METRICS, "success_auc": auc}


def table(groups: list[Group], resamples: int = RESAMPLES, seed: int = 0) -> str:
    """The groups as plain text: a block per curriculum, a section per stage, lines per method."""
    stages = figures(groups, resamples, seed)
    lines: list[str] = []
    for title in dict.fromkeys(s.title for s in stages):
        lines += [title, f"  median [95% CI] and mean [95% CI] over seeds (bootstrap, {resamples:,} resamples)"]
        for section in (s for s in stages if s.title == title):
            lines += ["", f"stage {section.index}: {section.stage}",
                      f"  {'method':<14}{'':<24}{'n':>5}  {'median [95% CI]':<30}mean [95% CI]"]
            for method in section.methods:
                lines += _method_lines(method, section.horizon)
        lines.append("")
    return "\n".join(lines)


def _method_lines(figures: MethodFigures, horizon: int) -> list[str]:
    group, seeds = figures.group, sorted(figures.group.seeds)
    lines = [f"  {group.method:<14}{'recovered':<24}{f'{len(group.recovered)}/{len(seeds)}':>5}  of seeds "
             + ", ".join(map(str, seeds))]
    for key, metric in _metrics(horizon).items():
        found = figures.estimates[key]
        marked = metric.label + (" *" if key == RECOVER and (found.n if found else 0) < len(seeds) else "")
        if found is None:
            lines.append(f"  {'':<14}{marked:<24}{0:>5}  -")
            continue
        median_format, mean_format = metric.median_format, metric.mean_format
        median = f"{median_format.format(found.median)} [{', '.join(map(median_format.format, found.median_ci))}]"
        mean = f"{mean_format.format(found.mean)} [{', '.join(map(mean_format.format, found.mean_ci))}]"
        lines.append(f"  {'':<14}{marked:<24}{found.n:>5}  {median:<28}  {mean}")
    if found := figures.after_curriculum:
        lines.append(f"  {'':<14}{'after the curriculum':<24}{found.n:>5}  {found.median:.2f} "
                     f"[{found.median_ci[0]:.2f}, {found.median_ci[1]:.2f}]{'':<14}  {found.mean:.2f} "
                     f"[{found.mean_ci[0]:.2f}, {found.mean_ci[1]:.2f}]")
    if group.unrecovered:
        spent = "; ".join(f"seed {seed}: {r.env_steps:,} env steps, eval {r.eval_success:.2f}"
                          for seed, r in sorted(group.unrecovered.items()))
        lines.append(f"  {'':<14}* not recovered: {spent}")
    if group.missing:
        lines.append(f"  {'':<14}* no record (failed or not run yet): seeds {', '.join(map(str, group.missing))}")
    return lines
