"""The relaxed reachability that answers "unsolvable" before any engine: sound (what it calls
unreachable no plan reaches) and silent where it cannot prove anything."""

from __future__ import annotations

from kb_agent.kb.reachability import refutation
from kb_agent.pddl import Source, read_dir
from kb_agent.pddl.reader import read
from tests.conftest import POGOSTICK


def _kb(actions: str, init: str, goal: str, functions: str = "(count)"):
    domain = f"""(define (domain d) (:requirements :strips :numeric-fluents :conditional-effects
      :negative-preconditions :universal-preconditions)
      (:predicates (p) (q) (r)) (:functions {functions}) {actions})"""
    problem = f"(define (problem d1) (:domain d) (:init {init}) (:goal {goal}))"
    return read(Source(domain), Source(problem))


def test_a_goal_nothing_produces_is_refuted_with_its_reason():
    kb = _kb("(:action a :parameters () :precondition (p) :effect (q))", "", "(q)")
    assert refutation(kb, kb.task.init) == "relaxed-unreachable: (q)"


def test_a_reachable_goal_is_not_refuted():
    kb = _kb("(:action a :parameters () :precondition (p) :effect (q))", "(p)", "(q)")
    assert refutation(kb, kb.task.init) is None


def test_a_conditional_effect_counts_as_a_producer():
    kb = _kb("(:action a :parameters () :precondition (and) :effect (when (r) (q)))", "", "(q)")
    assert refutation(kb, kb.task.init) is None  # (r) is relaxed away: the relaxation may only add


def test_a_count_goes_the_way_its_effects_can_move_it():
    up = "(:action a :parameters () :precondition (and) :effect (increase (count) 2))"
    down = "(:action a :parameters () :precondition (and) :effect (decrease (count) 1))"
    assign = "(:action a :parameters () :precondition (and) :effect (assign (count) 0))"
    init = "(= (count) 3)"
    assert refutation(_kb(up, init, "(>= (count) 10)"), _kb(up, init, "(>= (count) 10)").task.init) is None
    kb = _kb(down, init, "(>= (count) 10)")
    assert refutation(kb, kb.task.init) == "relaxed-unreachable: (>= (count) 10)"
    kb = _kb(assign, init, "(<= (count) 1)")  # an assignment may move a count either way
    assert refutation(kb, kb.task.init) is None


def test_a_goal_that_holds_or_an_unreadable_part_is_never_refuted():
    kb = _kb("", "(p)", "(and (p) (or (q) (r)) (not (r)))")
    assert refutation(kb, kb.task.init) is None


def test_the_shipped_domain_is_reachable_and_a_lost_source_is_named():
    kb = read_dir(POGOSTICK)
    assert refutation(kb, kb.task.init) is None
    for name in [n for n in kb.operators if n.startswith("break")]:
        kb.disable_operator(name, "initial")  # the only source of logs gone
    reason = refutation(kb, kb.task.init)
    assert reason is not None and reason.startswith("relaxed-unreachable: ") and "pogo_stick" in reason
