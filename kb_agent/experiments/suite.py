"""The benchmark suite: every shipped novelty of every world, run on seeds, summed up.

A shipped novelty is a file of ``kb_agent/data/novelties/`` or of a domain folder's own
``novelties/``; it runs in the world its ``world:`` field names, as a curriculum of the plain
world, what it requires (recursively, in order), then itself. Only the last stage, the
novelty's own, is counted. Each (novelty, seed) is one run of a sweep
(:mod:`kb_agent.experiments.sweep`: a process per run, resumable), with the run's extras
off (``RunConfig.extras``). A run that failed counts as not recovered and is kept in every
count of runs; the measured numbers (env steps, experiments, scores) are over the runs that
finished.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from statistics import median

from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments.curriculum import Curriculum, from_novelties
from kb_agent.experiments.rundir import StageResult, load_results
from kb_agent.experiments.scoring import Ratio, StageScore, score_run
from kb_agent.experiments.sweep import RunOutcome, SweepRun, grid
from kb_agent.resources import DOMAINS, NOVELTIES, novelty_file, shipped_domains
from kb_agent.world.novelty import load_novelty

ALL = "ALL"


@dataclass(frozen=True)
class SuiteNovelty:
    """One shipped novelty as the suite runs it."""

    world: str  # its ``world:``, the shipped domain of that name
    name: str  # its file's stem
    file: Path
    chain: tuple[str, ...]  # the curriculum's novelty stages: what it requires, in order, then itself

    @property
    def label(self) -> str:
        """Its runs' name in the suite's folder (a name may be shipped for two worlds)."""
        return f"{self.world}-{self.name}"

    def curriculum(self) -> Curriculum:
        return from_novelties(self.world, list(self.chain))


def shipped_suite() -> list[SuiteNovelty]:
    """Every shipped novelty file, once, by world then name (the folders are globbed, so a
    file added to either is in the suite)."""
    files = [*NOVELTIES.glob("*.yaml"), *DOMAINS.glob("*/novelties/*.yaml")]
    suite = sorted((_entry(path) for path in files), key=lambda n: (n.world, n.name))
    labels = [n.label for n in suite]
    if twice := sorted({label for label in labels if labels.count(label) > 1}):
        raise KBAgentError(f"two shipped novelty files have the name and world of {', '.join(twice)}: "
                           + ", ".join(str(n.file) for n in suite if n.label in twice))
    return suite


def _entry(path: Path) -> SuiteNovelty:
    novelty = load_novelty(path)
    if novelty.world not in shipped_domains():
        raise SourceError(f"names world {novelty.world!r}, which no shipped domain is (shipped: "
                          f"{', '.join(shipped_domains())})", file=str(path), field="world")
    domain = DOMAINS / novelty.world
    chain = [*_requirements(novelty, domain, [str(path.resolve())]), path.stem]
    # a name reaches the domain's own novelties/ first: the file itself where another has its name
    if novelty_file(path.stem, domain).resolve() != path.resolve():
        chain[-1] = str(path)
    return SuiteNovelty(novelty.world, path.stem, path, tuple(chain))


def _requirements(novelty, domain: Path, seen: list[str]) -> list[str]:
    """What ``novelty`` requires, each after what it requires in turn, each once."""
    chain: list[str] = []
    for name in novelty.requires:
        file = str(novelty_file(name, domain).resolve())
        if file in seen:
            raise SourceError(f"requires itself, through {' -> '.join([*seen, file])}", file=seen[0],
                              field="requires")
        chain += [n for n in [*_requirements(load_novelty(file), domain, [*seen, file]), name] if n not in chain]
    return chain


def select(suite: list[SuiteNovelty], worlds: Iterable[str] = (), names: Iterable[str] = ()) -> list[SuiteNovelty]:
    """The novelties of ``worlds`` (all when none is named) called ``names`` (all when none
    is named); an unknown world, a world without novelties or an unknown name is an error
    saying what there is."""
    worlds, names = list(dict.fromkeys(worlds)), list(dict.fromkeys(names))
    counts = {world: sum(n.world == world for n in suite) for world in shipped_domains()}
    having = ", ".join(f"{world} ({count})" for world, count in counts.items() if count)
    for world in worlds:
        if world not in counts:
            raise KBAgentError(f"--world {world!r}: no such world; shipped worlds: {', '.join(counts)}")
        if not counts[world]:
            raise KBAgentError(f"--world {world!r}: ships no novelty; worlds with novelties: {having}")
    chosen = [n for n in suite if not worlds or n.world in worlds]
    for name in names:
        if not any(n.name == name for n in chosen):
            elsewhere = sorted(n.world for n in suite if n.name == name)
            raise KBAgentError(
                f"--novelty {name!r}: a novelty of {', '.join(elsewhere)}, not of --world {', '.join(worlds)}"
                if elsewhere else f"--novelty {name!r}: no such shipped novelty; shipped: "
                + "; ".join(f"{w}: {', '.join(n.name for n in suite if n.world == w)}" for w in counts if counts[w]))
    return [n for n in chosen if not names or n.name in names]


def suite_runs(novelties: list[SuiteNovelty], method: str, seeds: int, out: Path,
               make_config: Callable[[str, int], object]) -> list[SweepRun]:
    """The sweep's runs, seed-major: a suite stopped early has every novelty on its first seeds."""
    runs = [run for n in novelties for run in grid(n.label, n.curriculum(), [method], range(seeds), out, make_config)]
    return sorted(runs, key=lambda run: run.config.seed)


# --- what a run measured -------------------------------------------------------------------


@dataclass(frozen=True)
class SuiteRow:
    """One run's novelty stage: its result and score, or why there is none."""

    world: str
    novelty: str
    seed: int
    status: str  # the sweep's: done | skipped (complete before) | failed
    error: str = ""  # a failure's line, or why the stage could not be scored
    result: StageResult | None = None  # the last stage's metrics; None for a failed run
    score: StageScore | None = None
    seconds: float = 0.0  # the run's wall time in this suite (0 when complete before)

    @property
    def recovered(self) -> bool:
        return self.result is not None and self.result.recovered

    @property
    def zero_rl(self) -> bool:
        return self.recovered and self.result.learning_steps == 0

    def as_json(self) -> dict:
        r, s = self.result, self.score
        measured = {} if r is None else {name: getattr(r, name) for name in (
            "env_steps", "learning_steps", "experiments", "planner_calls", "eval_success", "eval_episodes",
            "wall_time")}
        scores = {} if s is None else {name: [getattr(s, name).hits, getattr(s, name).total] for name in RATIOS}
        return {"world": self.world, "novelty": self.novelty, "seed": self.seed, "status": self.status,
                "error": self.error, "recovered": self.recovered, "zero_rl": self.zero_rl, **measured, **scores}


RATIOS = ("pre_precision", "pre_recall", "eff_precision", "eff_recall")


def read_row(novelty: SuiteNovelty, run: SweepRun, outcome: RunOutcome) -> SuiteRow:
    """The run's last stage as its directory holds it, scored (:func:`score_run`)."""
    row = dict(world=novelty.world, novelty=novelty.name, seed=run.config.seed, status=outcome.status,
               seconds=outcome.seconds)
    if outcome.status == "failed":
        return SuiteRow(**row, error=outcome.error)
    last = len(run.curriculum.stages) - 1
    result = next((r for r in load_results(run.run_dir) if r.index == last), None)
    if result is None:
        return SuiteRow(**{**row, "status": "failed"}, error="the run ended with no record of its last stage")
    try:
        scores = score_run(run.run_dir)
    except KBAgentError as err:
        return SuiteRow(**row, result=result, error=f"not scored: {err}")
    return SuiteRow(**row, result=result, score=next((s for s in scores if s.stage == result.stage), None))


# --- summed up -----------------------------------------------------------------------------


def nearest_rank(values: list[float], share: float) -> float:
    """The ``share`` percentile by nearest rank: the least value with at least that share of
    the values at or below it (p90 of 10 values is the 9th smallest)."""
    ordered = sorted(values)
    return ordered[max(math.ceil(share * len(ordered)), 1) - 1]


@dataclass(frozen=True)
class Summary:
    """A group of rows (a world, a novelty, or all) summed up."""

    label: str
    rows: tuple[SuiteRow, ...]

    @property
    def runs(self) -> int:
        return len(self.rows)

    @property
    def failed(self) -> int:
        return sum(r.status == "failed" for r in self.rows)

    @property
    def recovered(self) -> int:
        return sum(r.recovered for r in self.rows)

    @property
    def zero_rl(self) -> int:
        return sum(r.zero_rl for r in self.rows)

    def values(self, name: str) -> list:
        """A metric of the runs that finished (a failed run measured nothing)."""
        return [getattr(r.result, name) for r in self.rows if r.result is not None]

    def median(self, name: str) -> float | None:
        values = self.values(name)
        return median(values) if values else None

    def p90(self, name: str) -> float | None:
        values = self.values(name)
        return nearest_rank(values, 0.9) if values else None

    def ratio(self, name: str) -> Ratio:
        """A score summed as counts over the scored runs."""
        scored = [getattr(r.score, name) for r in self.rows if r.score is not None]
        return Ratio(sum(s.hits for s in scored), sum(s.total for s in scored))

    def as_json(self) -> dict:
        numbers = {f"{name}_{how}": getattr(self, how)(name) for name in METRICS for how in ("median", "p90")}
        return {"label": self.label, "runs": self.runs, "failed": self.failed, "recovered": self.recovered,
                "zero_rl": self.zero_rl, **numbers, "experiments_total": sum(self.values("experiments")),
                **{name: [self.ratio(name).hits, self.ratio(name).total] for name in RATIOS}}


METRICS = ("env_steps", "learning_steps", "experiments", "planner_calls", "eval_success")


def by_world(rows: list[SuiteRow]) -> list[Summary]:
    """A summary per world, in the rows' order, then one of all of them."""
    worlds = list(dict.fromkeys(r.world for r in rows))
    return [*(Summary(w, tuple(r for r in rows if r.world == w)) for w in worlds), Summary(ALL, tuple(rows))]


def by_novelty(rows: list[SuiteRow]) -> list[Summary]:
    """A summary per (world, novelty), labelled ``world/novelty``, in the rows' order."""
    keys = list(dict.fromkeys((r.world, r.novelty) for r in rows))
    return [Summary(f"{w}/{n}", tuple(r for r in rows if (r.world, r.novelty) == (w, n))) for w, n in keys]
