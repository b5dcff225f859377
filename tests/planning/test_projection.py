"""Planning on a projection with the counts that only gate actions held static, kept only
when the full model confirms the plan."""

from __future__ import annotations

from dataclasses import replace

import pytest

from kb_agent.kb import Compare, FluentRef, Not, Num
from kb_agent.kb.effects import NumericEffect
from kb_agent.pddl import read_dir
from kb_agent.planning import Planner, PlanStatus
from kb_agent.planning import planner as planner_module
from kb_agent.planning.projection import gating_functions, held_static
from tests.conftest import FIXTURES_DIR

PLATEAU = FIXTURES_DIR / "plateau" / "fence_learned_approach"


def test_world_counts_only_gate_and_the_inventory_is_the_goal(pogostick_kb):
    """``world`` is tested only as ``(>= (world ?to) 1)``; ``inventory`` is in the goal."""
    assert gating_functions(pogostick_kb) == {"world"}
    projected, static = held_static(pogostick_kb)
    assert static == {"world"}
    assert not any(isinstance(e, NumericEffect) and e.fluent.fluent == "world"
                   for op in projected.operators.values() for e in op.effects)
    assert any(isinstance(e, NumericEffect) and e.fluent.fluent == "world"  # the KB itself is unchanged
               for op in pogostick_kb.operators.values() for e in op.effects)


@pytest.mark.parametrize("test", [
    Compare("<=", FluentRef("world", ("?to",)), Num(3)),                # an upper bound
    Not(Compare(">=", FluentRef("world", ("?to",)), Num(1))),           # a lower bound negated
    Compare(">=", FluentRef("world", ("?to",)), FluentRef("inventory", ("?to",))),  # not a constant
])
def test_a_count_read_otherwise_than_as_a_lower_bound_is_not_held_static(pogostick_kb, test):
    op = pogostick_kb.operators["break"]
    pogostick_kb.operators["break"] = replace(op, precondition=test, params=(("?to", "physobj"),))
    assert "world" not in gating_functions(pogostick_kb)


def test_a_count_the_goal_names_is_not_held_static(pogostick_kb):
    pogostick_kb.set_task(replace(pogostick_kb.task, goal=Compare(">=", FluentRef("world", ("air",)), Num(90))))
    assert "world" not in gating_functions(pogostick_kb)


def _engine(answers: dict[bool, tuple]):
    """A stand-in for ENHSP in a unit test of the adapter: it times out on the full model
    and answers from ``answers[projected]`` on the projection (told apart by its text)."""
    calls = []

    def solve(domain, problem, engine, timeout, search=""):
        projected = "(decrease (world tree) 1)" not in domain
        calls.append(projected)
        return answers[projected]
    return solve, calls


def test_the_projection_is_asked_after_a_timeout_and_its_plan_kept_when_confirmed(pogostick_kb, monkeypatch):
    plan = Planner(timeout=30).solve(pogostick_kb).plan  # the real plan, as the projection's answer
    solve, calls = _engine({False: (PlanStatus.TIMEOUT, [], ""),
                            True: (PlanStatus.SOLVED, [(s.operator, s.args) for s in plan], "")})
    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", solve)
    planner = Planner(timeout=1)
    result = planner.solve(pogostick_kb)
    assert result.solved and result.plan == plan
    assert calls == [False, True] and "world held static" in result.warnings[0]
    init = pogostick_kb.task.init
    fewer_trees = replace(init, values=dict(init.values) | {FluentRef("world", ("tree",)): 4})
    planner.solve(pogostick_kb, init=fewer_trees)  # the same domain: the projection is asked first
    assert calls[2:] == [True]


def test_a_projected_plan_the_full_model_refutes_is_not_kept(pogostick_kb, monkeypatch):
    """Five crafts of a pogo stick from nothing: the projection's answer is wrong, and the
    planner goes on with the full model's other searches."""
    solve, calls = _engine({False: (PlanStatus.TIMEOUT, [], ""),
                            True: (PlanStatus.SOLVED, [("craft_pogo_stick", ())], "")})
    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", solve)
    result = Planner(timeout=1).solve(pogostick_kb)
    assert result.status is PlanStatus.TIMEOUT
    assert calls[:2] == [False, True] and not any(calls[2:])


def test_enhsp_lost_on_a_plateau_of_learned_counts_plans_on_the_projection():
    """The learned ``approach`` of the fence (seed 0) changes two counts on every run: ENHSP's
    searches met no state twice and found nothing in 20 s; held static, it plans in 1 s."""
    kb = read_dir(PLATEAU)
    planner = Planner(timeout=8)  # the full model's first search gives up; the projection's answers
    result = planner.solve(kb)
    assert result.solved, result.message
    assert kb.validate_plan(result.as_pairs())
    assert planner.timeouts >= 1 and "world held static" in result.warnings[0]
