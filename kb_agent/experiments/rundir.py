"""A run's directory on disk: ``config.json`` (the run's identity), ``metrics.jsonl`` (a
:class:`StageResult` per stage) and ``knowledge/NN_<stage>/`` (the KB after the stage, as a
domain folder). A stage is on disk whole or not at all, so a killed run resumes from the
stages finished in order (:func:`finished`)."""

from __future__ import annotations

import json
import shutil
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from kb_agent.errors import KBAgentError, SourceError
from kb_agent.files import read_json, read_records, write_text
from kb_agent.pddl import write

if TYPE_CHECKING:
    from kb_agent.agent import Agent, QuietReporter
    from kb_agent.experiments.curriculum import Curriculum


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
    """Every stage result in a run's metrics file (a torn last line, from a kill, is dropped)."""
    path = run_dir / "metrics.jsonl"
    if not path.is_file():
        return []
    results = []
    for number, data in enumerate(read_records(path), start=1):
        try:
            data["curves"] = [[tuple(p) for p in c] for c in data["curves"]]
            results.append(StageResult(**data))
        except (KeyError, TypeError) as err:
            raise SourceError(f"not a stage record: {err}", file=str(path), line=number) from None
    return results


def finished(run_dir: Path, curriculum: Curriculum, reporter: QuietReporter) -> list[StageResult]:
    """The stages finished in the curriculum's order: a metrics record with the stage's index
    and name and its knowledge folder. What follows the first stage not finished runs again,
    so its records are dropped from the metrics file."""
    records = load_results(run_dir)
    done = []
    for index, stage in enumerate(curriculum.stages):
        match = [r for r in records if r.index == index and r.stage == stage.label]
        if not match or not stage_dir(run_dir, index, stage.label).is_dir():
            if match:
                reporter.emit("warning", f"stage {index} ({stage.label}) has a metrics record but no folder "
                              f"{stage_dir(run_dir, index, stage.label)}: it runs again, with those after it")
            break
        done.append(match[-1])
    if len(done) != len(records):
        write_text(run_dir / "metrics.jsonl", "".join(json.dumps(asdict(r)) + "\n" for r in done))
    return done


def claim(run_dir: Path, wanted: dict, resume: bool) -> None:
    """Make ``run_dir`` this run's (its ``config.json`` the run's identity), or check that it
    is: a directory holding another run is refused, one holding this run only with ``resume``."""
    if run_dir.exists() and not run_dir.is_dir():
        raise KBAgentError(f"{run_dir}: is a file, expected a run directory (or a path that does not exist yet)")
    path = run_dir / "config.json"
    if path.is_file():
        saved = read_json(path)
        if not resume:
            raise KBAgentError(f"{run_dir} already holds a run; pass --resume to continue it or pick another --run-dir")
        if saved != wanted:
            raise KBAgentError(f"{run_dir} holds a run with another configuration; pick another --run-dir")
    else:
        try:
            run_dir.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise KBAgentError(f"{run_dir}: cannot make the run directory: {err.strerror or err}") from None
        write_text(path, json.dumps(wanted, indent=2) + "\n")
