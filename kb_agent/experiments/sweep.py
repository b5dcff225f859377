"""Sweeps: a grid of (curriculum x method x seed) runs, each a normal run in its own directory.

Every run is :func:`kb_agent.experiments.runner.run_curriculum` with ``resume=True`` in
``<sweep dir>/<curriculum>-<method>-s<seed>/``, so a sweep stopped at any point continues
where it stopped; runs whose every stage is on disk are skipped without starting a process.
Each run has a process of its own (a fresh one per run, on both backends): nothing one run
leaves in memory can reach the next, so a run's metrics depend on its seed and config only,
not on which worker ran it or in what order, and the local and Ray backends agree.

A run that raises, or whose process dies, is reported (which run, the one-line error) and
the others go on. The local backend gives each run a ``ProcessPoolExecutor`` of one spawned
process (a fork would copy the parent's threads and its planner's pipes), ``workers`` of
them at a time: a worker that dies breaks its pool, and a pool shared by all runs would
fail every run it held without saying which one killed it. ``ray`` is Ray's own task
API (``max_calls=1``: a fresh worker per run too), on a local instance or a cluster.
"""

from __future__ import annotations

import os
import socket
import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

from kb_agent.agent.methods import get_method
from kb_agent.errors import KBAgentError, describe
from kb_agent.experiments.curriculum import Curriculum
from kb_agent.experiments.runner import RunConfig, check_run, identity, load_results, run_curriculum, stage_dir
from kb_agent.files import read_json

# how to get Ray: kb-agent is on no package index, so ``kb-agent[ray]`` resolves nowhere; the
# version is the one pyproject.toml's ``ray`` extra pins
RAY_INSTALL = "the ray backend needs Ray: pip install 'ray==2.60.1' (or pip install -e '.[ray]' in a checkout)"


@dataclass(frozen=True)
class SweepRun:
    """One cell of the grid: a curriculum, a run config (method, seed, ...) and where it is kept."""

    label: str  # the curriculum's name (its file's stem)
    curriculum: Curriculum
    config: RunConfig
    run_dir: Path
    eval_every: int | None = None  # the protocol's evaluation schedule during learning: costed, not run

    @property
    def name(self) -> str:
        return self.run_dir.name


@dataclass(frozen=True)
class RunOutcome:
    name: str
    status: str  # "done" | "skipped" (complete before the sweep) | "failed"
    seconds: float = 0.0
    stages: int = 0
    recovered: int = 0  # stages whose evaluation met the threshold
    error: str = ""  # the one line a failure is reported with
    details: str = ""  # its traceback, for --debug


def grid(label: str, curriculum: Curriculum, methods: list[str], seeds: Iterable[int], sweep_dir: Path,
         make_config: Callable[[str, int], RunConfig], eval_every: int | None = None) -> list[SweepRun]:
    """The runs of one curriculum, seed-major: a sweep stopped early has every method on its first seeds."""
    sweep_dir = Path(sweep_dir).absolute()  # a worker, or a Ray node, may start elsewhere
    return [SweepRun(label, curriculum, make_config(method, seed), sweep_dir / f"{label}-{method}-s{seed}", eval_every)
            for seed in seeds for method in methods]


def check_sweep(runs: list[SweepRun]) -> None:
    """Everything a sweep needs, before any of it runs: each curriculum with each method
    (worlds, novelties, agent.yaml; see :func:`check_run`), and each run directory free or
    holding the same run (never another configuration's)."""
    checked = set()
    for run in runs:
        key = (run.label, run.config.method)
        if key not in checked:
            check_run(run.curriculum, run.config)
            checked.add(key)
        if run.run_dir.exists() and not run.run_dir.is_dir():
            raise KBAgentError(f"{run.run_dir}: is a file, expected a run directory")
        saved = run.run_dir / "config.json"
        if saved.is_file() and read_json(saved) != identity(run.curriculum, run.config):
            raise KBAgentError(f"{run.run_dir} holds a run with another configuration (its config.json); give another folder of runs")


def is_complete(run: SweepRun) -> bool:
    """Every stage of the curriculum has its metrics record and its knowledge folder."""
    if not (run.run_dir / "config.json").is_file():
        return False
    records = {(r.index, r.stage) for r in load_results(run.run_dir)}
    return all((index, stage.label) in records and stage_dir(run.run_dir, index, stage.label).is_dir()
               for index, stage in enumerate(run.curriculum.stages))


@dataclass(frozen=True)
class Cost:
    """What a grid spends at most, counting one learning attempt of the whole budget per
    learning stage (an attempt stops early at the threshold; a stage may make several)."""

    runs: int
    stages: int
    learning_stages: int  # those with a novelty; every stage for a method without a planner
    training_steps: int
    eval_episodes: int  # after each stage, of at most max_steps env steps each
    eval_steps: int
    schedule_episodes: int = 0  # evaluations during learning, every eval_every training steps,
    schedule_steps: int = 0  # of at most episode_steps env steps each (the paper's protocol)


def cost(runs: list[SweepRun]) -> Cost:
    totals = dict.fromkeys(("stages", "learning_stages", "training_steps", "eval_episodes", "eval_steps",
                            "schedule_episodes", "schedule_steps"), 0)
    for run in runs:
        budget, stages = run.config.learning_budget(), run.curriculum.stages
        learning = len(stages) if not get_method(run.config.method).planning else sum(bool(s.novelty or s.remove) for s in stages)
        every = run.eval_every
        schedule = learning * (budget.total_steps // every) * run.config.eval_episodes if every else 0
        for name, value in (("stages", len(stages)), ("learning_stages", learning),
                            ("training_steps", learning * budget.total_steps),
                            ("eval_episodes", len(stages) * run.config.eval_episodes),
                            ("eval_steps", len(stages) * run.config.eval_episodes * run.config.max_steps),
                            ("schedule_episodes", schedule), ("schedule_steps", schedule * budget.episode_steps)):
            totals[name] += value
    return Cost(len(runs), **totals)


def run_one(run: SweepRun) -> RunOutcome:
    """One run in the process it was sent to, its failure returned as an outcome (an
    exception object might not survive the trip back: only its line is sent)."""
    start = time.perf_counter()
    try:
        results = run_curriculum(run.curriculum, run.config, run.run_dir, resume=True)
    except Exception as err:
        return RunOutcome(run.name, "failed", time.perf_counter() - start, error=describe(err)[1],
                          details=traceback.format_exc())
    return RunOutcome(run.name, "done", time.perf_counter() - start, len(results), sum(r.recovered for r in results))


def run_sweep(runs: list[SweepRun], backend: str = "local", workers: int | None = None, address: str | None = None,
              on_outcome: Callable[[RunOutcome], None] = lambda outcome: None,
              task: Callable[[SweepRun], RunOutcome] = run_one) -> list[RunOutcome]:
    """Run every run not complete yet, ``workers`` at a time (default: one per core; on a
    Ray cluster, as many as it schedules); ``on_outcome`` hears of each run as it ends.
    ``task`` is what a worker does with a run (tests replace it to fail on purpose)."""
    check_backend(backend, address)
    outcomes, todo = [], []
    for run in runs:
        if is_complete(run):
            outcomes.append(RunOutcome(run.name, "skipped", stages=len(run.curriculum.stages),
                                       recovered=sum(r.recovered for r in load_results(run.run_dir))))
            on_outcome(outcomes[-1])
        else:
            todo.append(run)
    if todo:
        for outcome in BACKENDS[backend](todo, task, workers, address):
            outcomes.append(outcome)
            on_outcome(outcome)
    order = {run.name: i for i, run in enumerate(runs)}
    return sorted(outcomes, key=lambda o: order[o.name])


def check_backend(backend: str, address: str | None) -> None:
    """The backend exists and, for Ray, is installed and its cluster (when named) answers."""
    if backend not in BACKENDS:
        raise KBAgentError(f"unknown backend {backend!r}; expected one of {', '.join(BACKENDS)}")
    if backend == "local" and address is not None:
        raise KBAgentError("--address names a Ray cluster: give it with --backend ray")
    if backend == "ray":
        try:
            import ray  # noqa: F401
        except ImportError:
            raise KBAgentError(RAY_INSTALL) from None
        if address not in (None, "auto", "local"):
            check_address(address)


def _local(runs: list[SweepRun], task, workers: int | None, address: str | None) -> Iterator[RunOutcome]:
    workers = min(workers or os.cpu_count() or 1, len(runs))
    context = get_context("spawn")
    waiting, running = list(runs), {}
    try:
        while waiting or running:
            while waiting and len(running) < workers:
                run = waiting.pop(0)
                pool = ProcessPoolExecutor(1, mp_context=context, initializer=_one_thread)
                running[pool.submit(task, run)] = run, pool
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in finished:
                run, pool = running.pop(future)
                pool.shutdown()
                yield _outcome(future, run)
    finally:  # an interrupt: the runs still going are stopped, to resume later, not left to run on
        for run, pool in running.values():
            _stop(pool)


def _outcome(future, run: SweepRun) -> RunOutcome:
    try:
        return future.result()
    except BrokenProcessPool:
        return RunOutcome(run.name, "failed", error="its worker process died (killed, out of memory, or a crash)")
    except Exception as err:  # the outcome did not come back whole
        return RunOutcome(run.name, "failed", error=describe(err)[1], details=traceback.format_exc())


def _stop(pool: ProcessPoolExecutor) -> None:
    """Kill a pool's worker now (Python 3.14 says so in public; before, only its own table knows it)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
    else:
        for process in list(getattr(pool, "_processes", {}).values()):
            process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


def _one_thread() -> None:
    """A run's torch on one thread (unless the user set it), as Ray gives a task of one CPU:
    the backends then compute alike, and a run per core is the parallelism already."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")


def _ray(runs: list[SweepRun], task, workers: int | None, address: str | None) -> Iterator[RunOutcome]:
    import ray

    started = not ray.is_initialized()
    if started:
        ray_init(address, workers)
    waiting, pending = list(runs), {}
    try:
        # max_calls=1: a fresh worker process per run, as on the local backend; no retries,
        # so a run whose worker dies is reported, not run again behind the sweep's back
        remote = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(task)
        limit = workers or len(runs)
        while waiting or pending:
            while waiting and len(pending) < limit:
                run = waiting.pop(0)
                pending[remote.remote(run)] = run
            ready, _ = ray.wait(list(pending), num_returns=1)
            run = pending.pop(ready[0])
            try:
                yield ray.get(ready[0])
            except ray.exceptions.RayError as err:  # its worker died, or the node it ran on
                yield RunOutcome(run.name, "failed", error=" ".join(str(err).split())[:300], details=str(err))
    finally:
        for ref in pending:  # an interrupt: a cluster would go on running them
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()


def ray_init(address: str | None, workers: int | None) -> None:
    """Connect to the Ray cluster at ``address`` (:func:`check_address` first: Ray itself
    waits minutes for an address that does not answer), or start a local instance of ``workers`` CPUs."""
    import logging

    import ray

    local = address in (None, "local")  # "local": a new instance, never one found running
    try:
        ray.init(address="local" if local else address, num_cpus=(workers or os.cpu_count()) if local else None,
                 include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
    except (ConnectionError, RuntimeError, ValueError) as err:
        raise KBAgentError(f"cannot start or reach Ray at {address or 'a local instance'}: "
                           f"{' '.join(str(err).split())[:200]}") from None


def check_address(address: str, timeout: float = 5.0) -> None:
    """Refuse a Ray address (``HOST:PORT`` or ``ray://HOST:PORT``) that no one answers at."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise KBAgentError(f"--address {address!r}: expected HOST:PORT, ray://HOST:PORT or auto")
    try:
        socket.create_connection((host, int(port)), timeout=timeout).close()
    except OSError as err:
        raise KBAgentError(f"Ray address {address} does not answer: {err.strerror or err}") from None


BACKENDS = {"local": _local, "ray": _ray}
