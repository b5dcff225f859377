"""A run's directory on disk: ``config.json`` (the run's identity), ``metrics.jsonl`` (a
:class:`StageResult` per stage, then the final KB's check: :func:`after_curriculum`) and ``knowledge/NN_<stage>/`` (the KB after the stage, as a
domain folder). A stage is on disk whole or not at all, so a killed run resumes from the
stages finished in order (:func:`finished`). One process at a time writes a run directory
(:func:`claim` holds its ``lock`` file), and a resume never drops a record: a directory whose
records do not fit the run is refused."""

from __future__ import annotations

import fcntl
import json
import os
import shutil
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING

from kb_agent.errors import KBAgentError, SourceError
from kb_agent.files import read_json, read_records, write_text
from kb_agent.pddl import write

if TYPE_CHECKING:
    from kb_agent.agent import Agent
    from kb_agent.experiments.curriculum import Curriculum
    from kb_agent.experiments.runner import RunConfig


@dataclass
class StageResult:
    index: int
    stage: str
    novelties: list[str]
    method: str
    seed: int
    learning_steps: int  # of env_steps, those RL executors took while learning (the paper's count)
    learning_episodes: int
    recovered: bool  # the stage's evaluation met the success threshold
    learned: list[str]  # operators written back (each once, in order; a refined one is not repeated)
    eval_success: float
    eval_episodes: int
    wall_time: float
    curves: list[list[tuple[int, float]]]  # success curve of each learning attempt
    operators: int  # operators in the KB after the stage (enabled)
    diff: str
    env_steps: int = 0  # every env step after the novelty until evaluation: plans, experiments, RL
    eval_steps: int = 0  # env steps of the evaluation episodes, reported apart
    experiments: int = 0  # actions the agent tried to learn what they do (not to follow a plan)
    planner_calls: int = 0  # plans asked for in the stage (cached answers included)
    # what the machine decides, like wall_time: engine runs (a timed-out call is run again with
    # more time), those that timed out, and the seconds spent in them
    planner_engine_runs: int = 0
    planner_timeouts: int = 0
    planner_seconds: float = 0.0
    # plans asked for by purpose (plan, replan, recovery, evaluation); of them, those the engine
    # was asked for (the rest came from the cache or were proved unsolvable by the relaxation,
    # planner_refuted), which depends on what an earlier run left in the plan cache
    planner_asked: dict[str, int] = field(default_factory=dict)
    planner_searched: dict[str, int] = field(default_factory=dict)
    planner_refuted: int = 0
    # the experiments of the stage by kind (one-step, and each source's: role, selection, amount,
    # doubt), those of recoveries that fell back to RL too; their sum is ``experiments``
    experiment_kinds: dict[str, int] = field(default_factory=dict)
    # success right after the novelty, before any learning: the KB the stage began with (a
    # fresh agent loaded from it), on the stage's evaluation maps, learning off
    jump_start: float | None = None

    MACHINE_DEPENDENT = ("wall_time", "planner_engine_runs", "planner_timeouts", "planner_seconds",
                         "planner_searched", "planner_refuted")


def stage_dir(run_dir: Path, index: int, label: str) -> Path:
    return run_dir / "knowledge" / f"{index:02d}_{label}"


def save_knowledge(agent: Agent, out: Path, domain: Path, previous, result: StageResult) -> None:
    """The KB after a stage, as a domain folder a fresh agent can load and plan with."""
    tmp = out.with_name(out.name + ".tmp")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    agent.save(tmp)
    write(agent.kb, tmp)
    shutil.copy(domain / "agent.yaml", tmp / "agent.yaml")
    (tmp / "diff.txt").write_text(result.diff + "\n")
    (tmp / "diagnoses.json").write_text(json.dumps(
        [r.as_dict(agent.kb) for r in agent.records if r.label == result.stage], indent=2) + "\n")
    if out.exists():
        shutil.rmtree(out)
    tmp.rename(out)  # a stage is on disk whole or not at all


def load_results(run_dir: Path) -> list[StageResult]:
    """Every stage result in a run's metrics file (a torn last line, from a kill, is dropped);
    a record with a field missing, unknown or of the wrong type is a SourceError naming the
    file, its line and the field."""
    from pydantic import TypeAdapter, ValidationError

    path = run_dir / "metrics.jsonl"
    if not path.is_file():
        return []
    adapter, names = TypeAdapter(StageResult), {f.name for f in fields(StageResult)}
    results = []
    for number, data in enumerate(read_records(path), start=1):
        if is_after(data):
            continue  # the final KB's check (:func:`after_curriculum`), not a stage
        if not isinstance(data, dict):
            raise SourceError("not a stage record: expected a JSON object", file=str(path), line=number)
        if unknown := sorted(set(data) - names):
            raise SourceError("not a field of a stage record", file=str(path), line=number, field=unknown[0])
        try:  # strict, as JSON: a string where a number belongs is refused, not formatted later
            results.append(adapter.validate_json(json.dumps(data), strict=True))
        except ValidationError as err:
            first = err.errors()[0]
            raise SourceError(f"not a stage record: {first['msg']}", file=str(path), line=number,
                              field=".".join(map(str, first["loc"]))) from None
    return results


def kept(r: StageResult, forgetting: dict[str, float] | None) -> float | None:
    """The final KB's success in stage ``r``'s world, by ``forgetting.json``'s key for it (None
    where it was not measured: the last stage is its own world, or the check has not run)."""
    return (forgetting or {}).get(f"{r.index:02d}_{r.stage}")


def backward_transfer(results: list[StageResult], forgetting: dict[str, float] | None) -> float | None:
    """The mean, over the earlier worlds, of the final KB's success there less that stage's own
    evaluation (Lopez-Paz and Ranzato's BWT: 0 is nothing forgotten, below 0 forgetting);
    None until the final KB's check has run."""
    gaps = [kept(r, forgetting) for r in results[:-1]]
    if not gaps or None in gaps:
        return None
    return sum(g - r.eval_success for g, r in zip(gaps, results)) / len(gaps)


AFTER = "after_curriculum"  # the key of metrics.jsonl's last record, the final KB's check


def is_after(record) -> bool:
    """Whether a metrics.jsonl record is the final KB's check, not a stage's."""
    return isinstance(record, dict) and AFTER in record and "stage" not in record


def after_record(results: list[StageResult], rates: dict[str, float]) -> dict:
    """The final KB's check as metrics.jsonl keeps it: ``after_curriculum`` (``rates``, its
    success, learning off, in each earlier stage's world), ``backward_transfer`` per world
    (that less the world's own evaluation) and its mean ``bwt``."""
    per_world = {f"{r.index:02d}_{r.stage}": k - r.eval_success for r in results if (k := kept(r, rates)) is not None}
    return {AFTER: rates, "backward_transfer": per_world, "bwt": backward_transfer(results, rates)}


def after_curriculum(run_dir: Path) -> dict | None:
    """metrics.jsonl's record of the final KB's check (:func:`after_record`), once made; None before."""
    path = run_dir / "metrics.jsonl"
    found = [r for r in read_records(path) if is_after(r)] if path.is_file() else []
    return found[-1] if found else None


def finished(run_dir: Path, curriculum: Curriculum, config: RunConfig) -> list[StageResult]:
    """The stages finished in the curriculum's order: a metrics record with the stage's index
    and name and its knowledge folder; the stages after them run (again). The records must be
    those of this run (``config``: RunConfig's fields), one per stage in order, each with its
    folder: anything else is refused, so a resume never deletes a record (one a config.json
    edited by hand no longer describes)."""
    path, stages, records = run_dir / "metrics.jsonl", curriculum.stages, load_results(run_dir)
    for number, record in enumerate(records, start=1):
        index = number - 1
        if index >= len(stages):
            raise SourceError(f"a record past the curriculum's {len(stages)} stages; {_ANOTHER}",
                              file=str(path), line=number)
        wanted = {"index": index, "stage": stages[index].label, "novelties": curriculum.novelties_at(index),
                  "method": config.method, "seed": config.seed, "eval_episodes": config.eval_episodes}
        for name, value in wanted.items():
            if getattr(record, name) != value:
                raise SourceError(f"{getattr(record, name)!r} where this run has {value!r}; {_ANOTHER}",
                                  file=str(path), line=number, field=name)
        if not stage_dir(run_dir, index, record.stage).is_dir():
            raise SourceError(f"stage {index} ({record.stage}) has no folder {stage_dir(run_dir, index, record.stage)}; "
                              f"{_ANOTHER}", file=str(path), line=number)
    return records


_ANOTHER = "the run directory holds another run or was changed: pick another --run-dir"


class RunLock:
    """The one writer of a run directory: an exclusive ``flock`` on its ``lock`` file, which
    holds the writer's pid. The kernel releases it when the process ends, however it ends, so
    a killed run leaves no stale lock."""

    def __init__(self, run_dir: Path):
        path = run_dir / "lock"
        try:
            self.fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as err:
            raise KBAgentError(f"{path}: cannot open the run directory's lock: {err.strerror or err}") from None
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(self.fd, 32, 0).decode(errors="replace").strip() or "unknown"
            os.close(self.fd)
            raise KBAgentError(f"run directory {run_dir} is in use by process {holder}") from None
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, f"{os.getpid()}\n".encode(), 0)

    def release(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)  # closing releases the flock
            self.fd = -1

    def __enter__(self) -> RunLock:
        return self

    def __exit__(self, *exc) -> None:
        self.release()


@contextmanager
def claim(run_dir: Path, wanted: dict, resume: bool, done: Callable[[], list[StageResult]]
          ) -> Iterator[list[StageResult]]:
    """Make ``run_dir`` this run's (its ``config.json`` the run's identity), or check that it
    is, and hold it while the run writes: a directory holding another run is refused, one
    holding this run only with ``resume``, one another process is writing always. Gives what
    ``done()`` finds finished (:func:`finished`, which refuses records not of this run);
    nothing is written before every check passed."""
    if run_dir.exists() and not run_dir.is_dir():
        raise KBAgentError(f"{run_dir}: is a file, expected a run directory (or a path that does not exist yet)")
    if _check_identity(run_dir, wanted, resume):
        done()  # its records checked too, before the lock file is written
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise KBAgentError(f"{run_dir}: cannot make the run directory: {err.strerror or err}") from None
    with RunLock(run_dir):
        ours = _check_identity(run_dir, wanted, resume)  # again: another writer may have begun it meanwhile
        results = done()
        if not ours:
            write_text(run_dir / "config.json", json.dumps(wanted, indent=2) + "\n")
        yield results


def _check_identity(run_dir: Path, wanted: dict, resume: bool) -> bool:
    """Whether ``run_dir`` holds this run already; another run, or this one without
    ``resume``, is refused (naming the first setting that differs)."""
    path = run_dir / "config.json"
    if not path.is_file():
        return False
    saved = read_json(path)
    if not resume:
        raise KBAgentError(f"{run_dir} already holds a run; pass --resume to continue it or pick another --run-dir")
    if saved != wanted:
        where, there, here = _difference(saved, wanted)
        raise KBAgentError(f"{run_dir} holds a run with another configuration ({where}: {there!r} in "
                           f"config.json, {here!r} now); pick another --run-dir")
    return True


def _difference(saved, wanted, where: str = "") -> tuple[str, object, object]:
    """The first place two JSON values differ, as (dotted path, saved value, wanted value)."""
    if isinstance(saved, dict) and isinstance(wanted, dict):
        for key in [*wanted, *(k for k in saved if k not in wanted)]:
            if saved.get(key, _MISSING) != wanted.get(key, _MISSING):
                return _difference(saved.get(key, _MISSING), wanted.get(key, _MISSING), f"{where}.{key}".lstrip("."))
    if isinstance(saved, list) and isinstance(wanted, list) and len(saved) == len(wanted):
        for k, (a, b) in enumerate(zip(saved, wanted)):
            if a != b:
                return _difference(a, b, f"{where}.{k}")
    return where or "the whole file", saved, wanted


class _Missing:
    def __repr__(self) -> str:
        return "nothing"


_MISSING = _Missing()
