"""The relaxed reachability that answers "unsolvable" before any engine: sound (what it calls
unreachable no plan reaches) and silent where it cannot prove anything."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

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


FIRE = """(:action blast :parameters () :precondition (and) :effect (and (p) (increase (count) 1)))
      (:action craft :parameters () :precondition (and (not (p)) (>= (count) 1)) :effect (q))"""


def test_a_need_only_an_operator_that_spoils_another_can_meet_is_refuted():
    """The ingredient's one source sets (p), which nothing reachable undoes, and the recipe
    needs (not (p)): no plan crafts, though the plain relaxation (negations taken as met)
    reaches the goal."""
    kb = _kb(FIRE, "(= (count) 0)", "(q)")
    assert refutation(kb, kb.task.init) == "relaxed-unreachable: (q) (never applicable: craft needs (not (p)))"


def test_an_atom_something_reachable_undoes_proves_nothing():
    undo = FIRE + "(:action douse :parameters () :precondition (r) :effect (not (p)))"
    kb = _kb(undo, "(= (count) 0) (r)", "(q)")
    assert refutation(kb, kb.task.init) is None  # blast, douse, craft
    kb = _kb(undo, "(= (count) 0)", "(q)")  # douse needs (r), which nothing gives: it undoes nothing
    assert refutation(kb, kb.task.init) is not None


def test_an_atom_only_a_conditional_effect_gives_is_not_surely_given():
    maybe = FIRE.replace("(and (p) (increase (count) 1))", "(and (when (r) (p)) (increase (count) 1))")
    kb = _kb(maybe, "(= (count) 0)", "(q)")
    assert refutation(kb, kb.task.init) is None  # where (r) is false, blast leaves (p) false


def test_an_atom_true_at_the_start_that_nothing_deletes_stops_what_needs_it_false():
    kb = _kb(FIRE, "(= (count) 0) (p)", "(q)")
    assert refutation(kb, kb.task.init) == "relaxed-unreachable: (q) (never applicable: craft needs (not (p)))"
    kb = _kb("", "(p)", "(not (p))")
    assert refutation(kb, kb.task.init) == "relaxed-unreachable: (not (p)) with the rest of the goal"


ATOMS = ("p", "q", "r")
_literal = st.tuples(st.sampled_from(ATOMS), st.booleans())  # (atom, true?)
_action = st.tuples(st.lists(_literal, max_size=2, unique_by=lambda x: x[0]),
                    st.lists(_literal, min_size=1, max_size=2, unique_by=lambda x: x[0]))


def _pddl(literals) -> str:
    return "(and " + " ".join(f"({a})" if true else f"(not ({a}))" for a, true in literals) + ")"


def _solvable(actions, init: frozenset, goal) -> bool:
    """Breadth-first search over the sets of true atoms: the ground truth."""
    seen, frontier = {init}, [init]
    while frontier:
        state = frontier.pop()
        if all((a in state) == true for a, true in goal):
            return True
        for pre, effects in actions:
            if all((a in state) == true for a, true in pre):
                after = (state - {a for a, true in effects if not true}) | {a for a, true in effects if true}
                if after not in seen:
                    seen.add(after)
                    frontier.append(after)
    return False


@settings(max_examples=300, derandomize=True, deadline=None)
@given(actions=st.lists(_action, max_size=4), init=st.sets(st.sampled_from(ATOMS)),
       goal=st.lists(_literal, min_size=1, max_size=2, unique_by=lambda x: x[0]))
def test_what_the_relaxation_refutes_no_search_solves(actions, init, goal):
    text = " ".join(f"(:action a{i} :parameters () :precondition {_pddl(pre)} :effect {_pddl(eff)})"
                    for i, (pre, eff) in enumerate(actions))
    kb = _kb(text, " ".join(f"({a})" for a in init), _pddl(goal))
    if refutation(kb, kb.task.init) is not None:
        assert not _solvable(actions, frozenset(init), goal), refutation(kb, kb.task.init)
