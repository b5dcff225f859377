"""Run an agent through a curriculum, with everything on disk as it goes
(:mod:`kb_agent.experiments.rundir` is the run directory).

A run directory holds ``config.json``; ``metrics.jsonl`` (one line per stage, written
atomically when the stage ends, then one of the final KB back in each earlier world);
``knowledge/NN_<stage>/`` with the KB as PDDL after that stage, its ``agent.yaml``, the
learned executors' checkpoints, the readable diff from the stage before and the diagnoses;
``report.html`` (self-contained: its plots are in it); and ``lock``, held by the one process
writing the directory. Everything a run needs (domain, agent.yaml, world, every stage's
novelties, the settings) is checked before any of it is written. A killed run resumes: the stages finished in order, matched by index and
name with both a metrics line and a knowledge folder, are read back and skipped.

Per stage the agent may learn during a few task episodes (the stage's ``episodes``), then it
is evaluated, learning off, on ``eval_episodes`` fresh seeds.
"""

from __future__ import annotations

import json
import threading
import time
from collections import Counter
from dataclasses import asdict, dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any

import gymnasium as gym

from kb_agent import seeds, version
from kb_agent.agent import Agent, LearningBudget, QuietReporter, agent_class, get_method
from kb_agent.agent.reporter import Logged
from kb_agent.agent.methods import DEFAULT_METHOD
from kb_agent.errors import KBAgentError
from kb_agent.files import append_record
from kb_agent.experiments.curriculum import Curriculum, Stage
from kb_agent.experiments.probes import EPISODE_GIF, film_episode, measure_forgetting, probe_success
from kb_agent.experiments.rundir import (
    StageResult, after_curriculum, after_record, claim, finished, load_results, save_knowledge, stage_dir,
)

__all__ = ["RunConfig", "StageResult", "check_run", "identity", "load_results", "run_curriculum", "run_stage",
           "stage_dir"]


@dataclass
class RunConfig:
    """Everything that decides a run (saved as config.json)."""

    method: str = DEFAULT_METHOD
    seed: int = 0
    eval_episodes: int = 100
    budget: dict[str, Any] = field(default_factory=dict)  # LearningBudget fields
    planner_timeout: float = 10.0  # wall-clock seconds of a first engine call ...
    # ... doubled on a timeout up to this, so load never changes a plan; a problem that does not
    # solve costs the whole ladder once (3 x 10 + 20 + 40 + 60 s), at 300 s it was 10 minutes
    planner_patience: float = 60.0
    max_steps: int = 400  # env steps per task episode
    engine: str = "enhsp"  # the UP planning engine (any one-shot planner UP has installed)
    # the probes a run's report shows and its metrics do not need, each a fresh agent on many
    # maps: jump-start (off: ``jump_start`` is None), the episode GIF, forgetting.json; what
    # the stages learn and measure is the same either way
    extras: bool = True

    def __post_init__(self) -> None:
        get_method(self.method)
        for name, least in (("eval_episodes", 1), ("max_steps", 1), ("seed", 0)):
            value = getattr(self, name)
            if not isinstance(value, int) or value < least:
                raise KBAgentError(f"run setting {name} must be an integer >= {least}, got {value!r}")
        if not isinstance(self.extras, bool):
            raise KBAgentError(f"run setting extras must be true or false, got {self.extras!r}")
        if not isinstance(self.engine, str) or not self.engine.strip():
            raise KBAgentError(f"run setting engine must name a planning engine, got {self.engine!r}")
        if not 0 < self.planner_timeout <= self.planner_patience:
            raise KBAgentError(f"run settings: 0 < planner_timeout <= planner_patience seconds, got "
                               f"{self.planner_timeout!r} and {self.planner_patience!r}")
        self.learning_budget()  # its own checks

    def planner(self, cache):
        """A planner with the run's timeouts over ``cache`` (a ``PlanCache``). It never waits out a
        timed-out problem twice: it timed out at the run's patience, which a busy machine does
        not change, so a second wait ends the same way (an evaluation's episodes met the same
        unsolvable problem each, 10 minutes apiece)."""
        from kb_agent.planning import Planner

        return Planner(self.engine, timeout=self.planner_timeout, patience=self.planner_patience, cache=cache,
                       retry_timeouts=False)

    def learning_budget(self) -> LearningBudget:
        try:
            return LearningBudget(**self.budget)
        except TypeError as err:
            raise KBAgentError(f"run setting budget: {err}") from None


RUN_LOG = "run.log"  # what the run said, in full, with times (appended to on resume)


def run_curriculum(curriculum: Curriculum, config: RunConfig, run_dir: str | Path,
                   reporter: QuietReporter | None = None, resume: bool = True,
                   plan_cache: Path | None = None) -> list[StageResult]:
    """Run every stage not already on disk; returns the results of all stages. All the run
    says, in full, also goes to ``run.log`` in ``run_dir`` (the probes' fresh agents, which
    report nothing, aside).

    Plans are cached on disk (in the run directory, or in ``plan_cache`` shared by runs),
    so a resumed run starts no JVM for a problem it has planned before. One process at a time
    writes a run directory; another is refused (:func:`~kb_agent.experiments.rundir.claim`)."""
    run_dir = Path(run_dir)
    reporter = reporter or QuietReporter()
    check_run(curriculum, config)
    with claim(run_dir, identity(curriculum, config), resume, lambda: finished(run_dir, curriculum, config)) as done:
        again = (run_dir / RUN_LOG).is_file()  # a run that died in its first stage resumes too
        log = Logged(reporter, run_dir / RUN_LOG, f"kb-agent {version()} {'resumed' if again else 'started'} "
                     f"{datetime.now().astimezone():%Y-%m-%d %H:%M:%S %Z}: {len(curriculum.stages)} stages, "
                     f"method {config.method}, seed {config.seed}")
        try:
            return _run(curriculum, config, run_dir, log, plan_cache, done)
        finally:
            log.close()


def _run(curriculum: Curriculum, config: RunConfig, run_dir: Path, reporter: QuietReporter,
         plan_cache: Path | None, done: list[StageResult]) -> list[StageResult]:
    """The stages not on disk yet (after those ``done``), run by the one writer of ``run_dir``."""
    from kb_agent.planning import PlanCache
    from kb_agent.world import make_env

    domain = curriculum.domain_dir()
    planner = config.planner(PlanCache(plan_cache or run_dir / "plan_cache"))
    planner.backend.prepare()  # the engine starts while the KB is read and the first world built
    start_dir = stage_dir(run_dir, len(done) - 1, done[-1].stage) if done else domain
    agent = agent_class(config.method).from_domain(start_dir, method=config.method, budget=config.learning_budget(),
                              planner=planner, seed=config.seed, reporter=reporter, max_steps=config.max_steps)
    if done:
        reporter.emit("message", f"resuming {run_dir}: {len(done)} stage(s) done, from {start_dir}")
    results = list(done)
    # probes (jump-start, the GIF, forgetting) plan apart, so they add nothing to a stage's
    # planner counts
    probes = config.planner(planner.cache)
    for index, stage in enumerate(curriculum.stages):
        if index < len(done):
            continue
        novelties = curriculum.novelties_at(index)
        began = stage_dir(run_dir, index - 1, results[-1].stage) if results else domain
        jump = (probe_success(began, make_env(domain, novelties, max_steps=config.max_steps), index, config, probes)
                if config.extras else None)
        env = make_env(domain, novelties, max_steps=config.max_steps)
        result = run_stage(agent, env, index, stage, novelties, config, reporter)
        result.jump_start = jump
        out = stage_dir(run_dir, index, stage.label)
        save_knowledge(agent, out, domain, previous=results[-1] if results else None, result=result)
        if config.extras:
            film_episode(out, domain, novelties, index, config, probes, out / EPISODE_GIF)
        results.append(result)
        append_record(run_dir / "metrics.jsonl", asdict(result))
    if config.extras and len(results) > 1:
        last = results[-1]
        began = time.perf_counter()
        reporter.emit("message", f"the final KB, learning off, back in each of the {len(results) - 1} earlier worlds")
        with Heartbeat(reporter, "the final KB's check", probes, _Shared()):
            rates = measure_forgetting(run_dir, stage_dir(run_dir, last.index, last.stage), curriculum, config, probes)
        if after_curriculum(run_dir) is None:  # a resumed run that checked before has its record
            append_record(run_dir / "metrics.jsonl", after_record(results, rates))
        reporter.emit("message", "the final KB back in each earlier world: "
                      + ", ".join(f"{world} {rate:.2f}" for world, rate in rates.items())
                      + f" ({time.perf_counter() - began:.0f} s)")
    return results


def check_run(curriculum: Curriculum, config: RunConfig) -> None:
    """Everything a run needs, checked before any work or write: the domain's PDDL and
    agent.yaml, every stage's world with its novelties, and every executor of agent.yaml
    naming actions the world has (an agent at first contact with the world before any novelty)."""
    from kb_agent.world import make_env

    domain = curriculum.domain_dir()
    envs = [make_env(domain, curriculum.novelties_at(i), max_steps=config.max_steps)
            for i in range(len(curriculum.stages))]
    probe = agent_class(config.method).from_domain(domain, method=config.method, budget=config.learning_budget())
    probe.meet(envs[0].reset(seed=config.seed)[1])


class _Shared:
    """A mutable count that a deep copy shares instead of copying."""

    def __init__(self) -> None:
        self.steps = 0

    def __deepcopy__(self, memo) -> _Shared:
        return self


class Heartbeat:
    """While a stage runs, a progress line every ``every`` s (its phase, planner calls, env
    steps, elapsed time), so a stage that plans or experiments for long is not silent."""

    def __init__(self, reporter, label: str, planner, counter: _Shared, every: float = 5.0):
        self.reporter, self.label, self.planner, self.counter, self.every = reporter, label, planner, counter, every
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._beat, daemon=True)

    def __enter__(self) -> Heartbeat:
        self._calls, self._start = self.planner.calls, time.perf_counter()
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()

    def _beat(self) -> None:
        while not self._stop.wait(self.every):
            self.reporter.emit("progress", f"  {self.label}: {self.planner.current_purpose}, "
                               f"{self.planner.calls - self._calls} planner calls, "
                               f"{self.counter.steps:,} env steps, {time.perf_counter() - self._start:.0f} s")


class StepCounter(gym.Wrapper):
    """Counts every step taken in an env, and in every copy of it (an executor's MDP deep-copies
    the world): the stage's honest count, whoever took the step."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.counts = _Shared()

    def step(self, action):
        self.counts.steps += 1
        return self.env.step(action)


def run_stage(agent: Agent, env, index: int, stage: Stage, novelties: list[str], config: RunConfig,
              reporter: QuietReporter) -> StageResult:
    """Learning episodes (until one succeeds with nothing new to learn, once the novelty has
    shown itself: a gap closed, or versions held in an earlier world led to the goal, planned
    with where the current operators gave none or brought back by a surprise; then, if RL
    learned an executor, ``stage.confirm`` more that use it, until one's repair by RL falls
    short), then evaluation. Every env step of the learning episodes (and of what they learn
    in) counts for the stage. A novelty that has not shown itself yet (nothing failed,
    nothing surprised) may on other maps (an obstacle that stood nowhere between the agent
    and its targets on the first map); the stage's episodes go on."""
    env = StepCounter(env)
    label = stage.label
    agent.enter_novelty(label)
    start, planner = time.perf_counter(), agent.planner
    counts = (planner.calls, planner.engine_runs, planner.timeouts, planner.seconds)
    asked, searched, refuted = Counter(planner.asked), Counter(planner.searched), planner.refuted
    before = agent.kb.snapshot()
    first_record, made = len(agent.records), Counter(agent.experiments)
    reporter.emit("message", f"\n== stage {index}: {label} (novelties: {', '.join(novelties) or 'none'})")

    def learn(episode: int, kind: str, surprises: bool = True):
        outcome = agent.run_episode(env, seed=seeds.learning_episode(config.seed, index, episode), learn=True,
                                    surprises=surprises)
        reporter.emit("event", f"{kind} episode {episode}: {'success' if outcome.success else 'failure'} "
                      f"in {outcome.steps} steps, learned {outcome.learned or 'nothing'}"
                      + (f", with versions held before: {', '.join(outcome.recalled)}" if outcome.recalled else ""))
        return outcome

    with Heartbeat(reporter, f"stage {label}", planner, env.counts):
        shown = False  # whether the novelty has shown itself: a gap closed, or a world the KB passed through
        for episode in range(stage.episodes):
            outcome = learn(episode, "learning")
            shown = shown or bool(outcome.recalled) or len(agent.records) > first_record
            if outcome.success and not outcome.learned and shown:
                break
        # confirming episodes put what was learned to use: a failure in them is learned from (an
        # executor refined where it failed), a surprise that blocks nothing is replanned from, as in
        # evaluation; a world that moves by itself would otherwise have them all to teach
        # coincidences as rules (docs/decisions/evidence.md).
        # The pure-HER baseline's one policy has no plan to be used in, nor anything refined in use;
        # an RL attempt that fell short wrote nothing back, so there is nothing to confirm
        if agent.plans and any(r.closed_by == "rl" and r.operators for r in agent.records[first_record:]):
            for episode in range(stage.episodes, stage.episodes + stage.confirm):
                tried = len(agent.records)
                learn(episode, "confirming", surprises=False)
                if any(r.closed_by == "rl" and not r.operators for r in agent.records[tried:]):
                    # a repair that used its whole budget and wrote nothing back: more episodes
                    # would fail there again and pay another budget each, confirming nothing
                    reporter.emit("event", f"confirming episode {episode}: its repair fell short, "
                                  "so the confirming ends")
                    break
        records = agent.records[first_record:]
        env_steps = env.counts.steps
        successes = sum(agent.run_episode(env, seed=seeds.evaluation_episode(config.seed, index, k),
                                          learn=False).success for k in range(config.eval_episodes))
    rate = successes / config.eval_episodes
    recovered = rate >= agent.budget.success_threshold
    reporter.emit("message", f"stage {label}: evaluation success {rate:.2f} over {config.eval_episodes} episodes "
                  f"after {env_steps:,} env steps" + ("" if recovered else " (not recovered)"))
    made = Counter(agent.experiments) - made  # the stage's experiments, by kind
    if not recovered:
        tried = [f"{r.failed_operator}: {r.closed_by} {r.steps:,} steps" for r in records]
        if made:  # experiments that closed nothing leave no record
            tried.append(f"{sum(made.values())} experiments ("
                         + ", ".join(f"{n} {kind}" for kind, n in sorted(made.items())) + ")")
        reporter.emit("warning", f"stage {label} not recovered: evaluation {rate:.2f} is below "
                      f"{agent.budget.success_threshold}; tried {', '.join(tried) or 'nothing'}")
    result = StageResult(index, label, novelties, config.method, config.seed,
                         sum(r.steps for r in records), sum(r.episodes for r in records),
                         recovered, list(dict.fromkeys(name for r in records for name in r.operators)),
                         rate, config.eval_episodes, time.perf_counter() - start,
                         [r.success_curve for r in records], len(agent.kb.enabled_operators()),
                         str(before.diff(agent.kb)), env_steps, env.counts.steps - env_steps,
                         sum(made.values()),
                         *(now - then for now, then in zip((planner.calls, planner.engine_runs, planner.timeouts,
                                                           planner.seconds), counts)))
    result.planner_asked = dict(sorted((Counter(planner.asked) - asked).items()))
    result.planner_searched = dict(sorted((Counter(planner.searched) - searched).items()))
    result.planner_refuted = planner.refuted - refuted
    result.experiment_kinds = dict(sorted(made.items()))
    return result


def identity(curriculum: Curriculum, config: RunConfig) -> dict:
    """What a run's config.json holds, as read back from it: a run directory belongs to
    one identity, and a run with another is refused rather than mixed into it."""
    from kb_agent.agent.config import DEFAULTS

    return json.loads(json.dumps({"curriculum": curriculum.model_dump(), "config": asdict(config),
                                  "agent_config": DEFAULTS.as_dict()}))
