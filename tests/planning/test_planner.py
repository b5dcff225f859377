"""The planner adapter: statuses, the plan cache, names mapped back, Java missing."""

from __future__ import annotations

import pytest

from kb_agent.kb import Atom
from kb_agent.pddl import format_domain, read_dir
from kb_agent.planning import PlanCache, Planner, PlanStatus
from kb_agent.planning import planner as planner_module
from tests.conftest import FIXTURES, POGOSTICK


def test_pogostick_plan_is_valid_and_ends_by_crafting(pogostick_kb):
    result = Planner(timeout=30).solve(pogostick_kb)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.plan[-1].operator == "craft_pogo_stick"
    assert pogostick_kb.validate_plan(result.as_pairs())


def test_unsolvable_is_a_status_not_a_crash(pogostick_kb):
    from dataclasses import replace

    kb = pogostick_kb
    # without its only maker, a pogo stick cannot be held
    kb.set_task(replace(kb.task, goal=Atom("holding", ("pogo_stick",))))
    kb.disable_operator("craft_pogo_stick", "test")
    result = Planner(timeout=30).solve(kb)
    assert result.status is PlanStatus.UNSOLVABLE, result.message


def test_java_missing_is_unavailable_with_the_fix(pogostick_kb, monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    result = Planner().solve(pogostick_kb)
    assert result.status is PlanStatus.UNAVAILABLE
    assert "java not found" in result.message and "openjdk-17" in result.message


def test_unknown_engine_is_unavailable(pogostick_kb):
    result = Planner(engine="no-such-planner").solve(pogostick_kb)
    assert result.status is PlanStatus.UNAVAILABLE
    assert "no-such-planner" in result.message


def test_second_identical_call_starts_no_engine(pogostick_kb, monkeypatch):
    planner = Planner(timeout=30)
    first = planner.solve(pogostick_kb)
    assert first.solved and not first.cached

    def no_engine(*args, **kwargs):
        raise AssertionError("the engine was started for a cached problem")

    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", no_engine)
    second = planner.solve(read_dir(POGOSTICK))  # an equal KB read afresh: same content, same key
    assert second.cached and second.plan == first.plan
    assert planner.engine_runs == 1 and planner.cache.hits == 1


def test_a_changed_meta_comment_starts_no_engine(pogostick_kb, monkeypatch):
    """An operator's meta (its support grows with every confirming run) is a comment to the
    engine: the problem is the same, so the answer is cached."""
    planner = Planner(timeout=30)
    first = planner.solve(pogostick_kb)
    name = "craft_plank"
    pogostick_kb.operators[name] = pogostick_kb.operators[name].with_meta(support=7)
    assert "support 7" in format_domain(pogostick_kb)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", lambda *a, **k: pytest.fail("engine started"))
    again = planner.solve(pogostick_kb)
    assert again.cached and again.plan == first.plan


def test_disk_cache_survives_a_new_planner(pogostick_kb, tmp_path, monkeypatch):
    first = Planner(timeout=30, cache=PlanCache(tmp_path)).solve(pogostick_kb)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", lambda *a, **k: pytest.fail("engine started"))
    again = Planner(timeout=30, cache=PlanCache(tmp_path)).solve(pogostick_kb)
    assert again.cached and again.plan == first.plan


def test_plan_names_map_back_to_the_kb_spelling(monkeypatch):
    kb = read_dir(FIXTURES[[p.name for p in FIXTURES].index("blocks")])
    # a unit test of our own adapter: the engine answers in lowercase, as UP does
    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve",
                        lambda *a, **k: (PlanStatus.SOLVED, [("pick-up", ("d",)), ("stack", ("d", "c"))], ""))
    result = Planner().solve(kb)
    assert [str(s) for s in result.plan] == ["(pick-up D)", "(stack D C)"]


@pytest.mark.parametrize("name", ["blocks", "gripper", "adl", "counters"])
def test_user_domains_plan_and_validate(name):
    kb = read_dir(FIXTURES[[p.name for p in FIXTURES].index(name)])
    result = Planner(timeout=30).solve(kb)
    assert result.solved, result.message
    assert kb.validate_plan(result.as_pairs())


def test_a_planner_told_so_does_not_wait_out_a_timeout_twice(pogostick_kb, monkeypatch):
    """A run's planner and its probes (retry_timeouts=False) meet the same KB over many
    episodes: a problem that timed out once times out again at once (a planner left at the
    default, retry_timeouts=True, tries again)."""
    calls = []

    def slow(*args, **kwargs):
        calls.append(args)
        return PlanStatus.TIMEOUT, [], "no plan within the timeout"

    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", slow)
    probe = Planner(timeout=1, retry_timeouts=False)
    first, again = probe.solve(pogostick_kb), probe.solve(pogostick_kb)
    assert first.status is again.status is PlanStatus.TIMEOUT and again.cached
    runs = len(calls)
    assert runs == probe.engine_runs and runs >= 1  # the portfolio's searches, once
    Planner(timeout=1).solve(pogostick_kb)
    assert len(calls) == 2 * runs  # a planner not told tries again


def test_a_hurried_planner_waits_one_doubling_and_leaves_the_problem_to_a_patient_call(pogostick_kb,
                                                                                       monkeypatch):
    """Hurried (at an impasse, where experiments go on), a problem is searched once per search
    of the portfolio within the timeout and once with twice it, not up to the patience, and
    not again while hurried; asked outside, the same problem gets the patience."""
    limits = []

    def slow(domain, problem, engine, timeout, search="", warm=False):
        limits.append(timeout)
        return PlanStatus.TIMEOUT, [], "no plan within the timeout"

    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", slow)
    planner = Planner(timeout=1, patience=8, retry_timeouts=False)
    with planner.hurried():
        assert planner.solve(pogostick_kb).status is PlanStatus.TIMEOUT
        hurried = len(limits)
        assert planner.solve(pogostick_kb).cached and len(limits) == hurried
    assert max(limits) == 2 and hurried == len(planner.profile.searches) + 2  # and the projection
    with planner.hurried():  # a new stretch (the next impasse): the problem is tried again
        planner.solve(pogostick_kb)
    assert len(limits) == 2 * hurried
    assert planner.solve(pogostick_kb).status is PlanStatus.TIMEOUT
    assert 8 in limits[2 * hurried:]  # the patience, outside
