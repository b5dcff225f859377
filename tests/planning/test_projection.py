"""Planning on a projection with the counts that only gate actions held static, kept only
when the full model confirms the plan."""

from __future__ import annotations

from dataclasses import replace

import pytest

from kb_agent.kb import Add, Atom, Compare, FluentRef, Imply, Not, Num, Or
from kb_agent.kb.effects import NumericEffect, When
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
    Imply(Compare(">", FluentRef("world", ("?to",)), Num(0)), Atom("facing", ("?to",))),  # ... as a condition
    Compare(">=", FluentRef("world", ("?to",)), FluentRef("inventory", ("?to",))),  # not a constant
])
def test_a_count_read_otherwise_than_as_a_lower_bound_is_not_held_static(pogostick_kb, test):
    op = pogostick_kb.operators["break"]
    pogostick_kb.operators["break"] = replace(op, precondition=test, params=(("?to", "physobj"),))
    assert "world" not in gating_functions(pogostick_kb)


def test_a_lower_bound_written_either_way_round_keeps_a_count_gating(pogostick_kb):
    op = pogostick_kb.operators["break"]
    reversed_bound = Compare("<", Num(0), FluentRef("world", ("tree",)))
    pogostick_kb.operators["break"] = replace(op, precondition=Or((reversed_bound, Atom("facing", ("tree",)))))
    assert gating_functions(pogostick_kb) == {"world"}


def test_a_count_a_conditional_effect_tests_as_an_upper_bound_is_not_held_static(pogostick_kb):
    op = pogostick_kb.operators["break"]
    when = When(Compare("<=", FluentRef("world", ("tree",)), Num(1)), (Add(Atom("facing", ("air",))),))
    pogostick_kb.operators["break"] = replace(op, effects=(*op.effects, when))
    assert "world" not in gating_functions(pogostick_kb)


def test_a_count_the_goal_names_is_not_held_static(pogostick_kb):
    pogostick_kb.set_task(replace(pogostick_kb.task, goal=Compare(">=", FluentRef("world", ("air",)), Num(90))))
    assert "world" not in gating_functions(pogostick_kb)


def _engine(answers: dict[bool, tuple]):
    """A stand-in for ENHSP in a unit test of the adapter: it answers from
    ``answers[projected]``, telling the projection by its text (break leaves the trees be)."""
    calls = []

    def solve(domain, problem, engine, timeout, search="", warm=False):
        projected = "(decrease (world tree) 1)" not in domain
        calls.append(projected)
        return answers[projected]
    return solve, calls


def _stub(monkeypatch, answers: dict[bool, tuple]) -> list[bool]:
    solve, calls = _engine(answers)
    monkeypatch.setattr(planner_module, "java_problem", lambda: None)
    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", solve)
    return calls


def test_the_projection_is_asked_once_the_model_timed_out_and_its_plan_kept_when_confirmed(pogostick_kb,
                                                                                        monkeypatch):
    plan = Planner(timeout=30).solve(pogostick_kb).plan  # the real plan, as the projection's answer
    calls = _stub(monkeypatch, {False: (PlanStatus.TIMEOUT, [], ""),
                                True: (PlanStatus.SOLVED, [(s.operator, s.args) for s in plan], "")})
    planner = Planner(timeout=1)
    result = planner.solve(pogostick_kb)
    assert result.solved and result.plan == plan
    assert calls == [False, False, False, True]  # the portfolio to the patience, then the projection
    assert "world held static" in result.warnings[0]
    assert planner.engine_runs == 4 and planner.timeouts == 3
    init = pogostick_kb.task.init
    fewer_trees = replace(init, values=dict(init.values) | {FluentRef("world", ("tree",)): 4})
    planner.solve(pogostick_kb, init=fewer_trees)  # the same domain: the projection is asked first
    assert calls[4:] == [True]


def test_a_projected_plan_the_full_model_refutes_is_not_kept(pogostick_kb, monkeypatch):
    """A pogo stick crafted from nothing: the projection's answer is wrong, the timeout stands,
    and the projection is not asked first for the next problem of the domain."""
    calls = _stub(monkeypatch, {False: (PlanStatus.TIMEOUT, [], ""),
                                True: (PlanStatus.SOLVED, [("craft_pogo_stick", ())], "")})
    planner = Planner(timeout=1)
    assert planner.solve(pogostick_kb).status is PlanStatus.TIMEOUT
    assert calls == [False, False, False, True]


def test_a_domain_projected_first_asks_its_projection_once_per_problem(pogostick_kb, monkeypatch):
    """Where the projection answered before, it is asked first; refused for a new problem, the
    model is searched to the patience and the projection is not asked again."""
    plan = Planner(timeout=30).solve(pogostick_kb).plan
    answers = {False: (PlanStatus.TIMEOUT, [], ""), True: (PlanStatus.SOLVED, [(s.operator, s.args) for s in plan], "")}
    calls = _stub(monkeypatch, answers)
    planner = Planner(timeout=1)
    assert planner.solve(pogostick_kb).solved
    answers[True] = (PlanStatus.SOLVED, [("craft_pogo_stick", ())], "")
    init = pogostick_kb.task.init
    fewer_trees = replace(init, values=dict(init.values) | {FluentRef("world", ("tree",)): 4})
    assert planner.solve(pogostick_kb, init=fewer_trees).status is PlanStatus.TIMEOUT
    assert calls[4:] == [True, False, False, False]
    assert planner.engine_runs == len(calls)


def test_enhsp_plans_the_projection_of_a_plateau_of_learned_counts(monkeypatch):
    """The learned ``approach`` of the fence (seed 0) changes two counts on every run; ENHSP's
    searches of that model met no state twice and found nothing in 20 s (README, Planner
    notes). Here the model's searches are cut short, and the real engine plans the
    projection, whose plan the full model confirms."""
    from kb_agent.planning import up_bridge

    real = up_bridge.solve

    def lost_on_the_model(domain, problem, engine, timeout, search="", warm=False):
        if "(decrease (world fence) 1)" in domain:
            return PlanStatus.TIMEOUT, [], ""
        return real(domain, problem, engine, timeout, search, warm)

    monkeypatch.setattr("kb_agent.planning.up_bridge.solve", lost_on_the_model)
    kb = read_dir(PLATEAU)
    assert any("(decrease (world fence) 1)" in str(e) for e in kb.operators["learned_approach_1"].effects)
    result = Planner(timeout=30).solve(kb)
    assert result.solved, result.message
    assert kb.validate_plan(result.as_pairs())
    assert result.warnings and "world held static" in result.warnings[0]
