"""ENHSP kept warm in the worker's JVM: a plan that depends on the PDDL text alone, whatever
the worker solved before, and a worker that dies with its JVM replaced without a word lost."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from kb_agent.pddl import read_dir
from kb_agent.planning import PlanCache, Planner, PlanStatus, up_bridge
from tests.conftest import FIXTURES_DIR, POGOSTICK

LEARNED = FIXTURES_DIR / "learned"  # two stages' KBs of a run of the paper's curriculum


def _plan(kb) -> tuple:
    """The warm engine's plan of ``kb``, asked afresh (no cache)."""
    result = Planner(timeout=60, cache=PlanCache(), backend="warm").solve(kb)
    assert result.solved, result.message
    return tuple(map(str, result.plan))


def test_a_warm_plan_does_not_depend_on_what_the_worker_solved_before():
    """ENHSP's static tables (objects, predicates, transitions by id) outlive a call: left in
    place, the axe stage's plan after the fire stage's differed from its plan in a fresh JVM.
    Restored before each call, the plan is the same after any history, in any worker."""
    axe, fire = read_dir(LEARNED / "axe_to_break"), read_dir(LEARNED / "fire")
    up_bridge._WORKER.stop()
    alone = _plan(axe)  # a fresh worker's first problem
    _plan(fire)
    _plan(read_dir(POGOSTICK))
    assert _plan(axe) == alone
    up_bridge._WORKER.stop()
    _plan(fire)  # another worker, another history
    assert _plan(axe) == alone


def test_a_worker_killed_mid_solve_is_replaced_and_the_next_call_plans():
    """The JVM dying (here its worker is killed from outside, as the OOM killer would) is one
    answer, not a crash; the call is asked again in a JVM of its own, and the worker after it
    is new."""
    kb = read_dir(LEARNED / "fire")
    _plan(read_dir(POGOSTICK))  # the worker is up
    victim = up_bridge._WORKER._process.pid
    answer: list = []
    thread = threading.Thread(target=lambda: answer.append(
        Planner(timeout=60, cache=PlanCache(), backend="warm").solve(kb)))
    thread.start()
    time.sleep(0.3)
    os.kill(victim, signal.SIGKILL)
    thread.join(120)
    assert answer and answer[0].status in (PlanStatus.SOLVED, PlanStatus.ERROR), answer
    assert len(answer[0].message.splitlines()) <= 1
    assert _plan(kb)  # a new worker plans
    assert up_bridge._WORKER._process.pid != victim


@pytest.mark.parametrize("backend", ["up", "warm"])
def test_both_backends_plan_a_learned_domain_the_kb_confirms(backend):
    kb = read_dir(LEARNED / "fire")
    result = Planner(timeout=60, cache=PlanCache(), backend=backend).solve(kb)
    assert result.solved, result.message
    assert kb.validate_plan(result.as_pairs())


def test_a_problem_too_big_for_the_jvm_is_one_error_and_the_next_call_plans(tmp_path, monkeypatch):
    """Out of memory in the warm JVM (its heap capped at 16 MB here) is an ``error`` naming
    the Java error; the worker ends after answering, and the next call gets a fresh JVM."""
    from kb_agent.pddl import read
    from kb_agent.planning.jvm import JVM_OPTIONS
    from tests.planning.test_planner_faults import ticks, write_pddl

    monkeypatch.setenv(JVM_OPTIONS, "-Xmx16m")
    up_bridge._WORKER.stop()
    kb = read(*write_pddl(tmp_path, ticks(2000)))
    result = Planner(timeout=120, cache=PlanCache(), backend="warm").solve(kb)
    assert result.status is PlanStatus.ERROR and "OutOfMemoryError" in result.message, result
    assert len(result.message.splitlines()) == 1
    monkeypatch.delenv(JVM_OPTIONS)
    up_bridge._WORKER.stop()
    assert _plan(read_dir(POGOSTICK))
