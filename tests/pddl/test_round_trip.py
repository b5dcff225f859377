"""PDDL in and out: read(write(kb)) == kb over every domain and fixture, and UP reads what we write."""

from __future__ import annotations

import warnings
from dataclasses import replace

import pytest

from kb_agent.kb import Entity, OperatorMeta
from kb_agent.pddl import Source, format_domain, format_problem, read, read_dir, round_trip
from tests.conftest import DOMAINS, FIXTURES

ALL = DOMAINS + FIXTURES
UP_UNREADABLE = {"clash"}  # UP itself refuses a predicate and an object of one name


@pytest.mark.parametrize("folder", ALL, ids=lambda p: p.name)
def test_round_trip(folder):
    kb = read_dir(folder)
    again = round_trip(kb)
    assert again == kb, str(kb.diff(again))
    assert format_domain(again) == format_domain(kb)  # writing is a fixed point


@pytest.mark.parametrize("folder", [p for p in ALL if p.name not in UP_UNREADABLE], ids=lambda p: p.name)
def test_unified_planning_reads_what_we_write(folder, tmp_path):
    from unified_planning.io import PDDLReader

    kb = read_dir(folder)
    (tmp_path / "d.pddl").write_text(format_domain(kb))
    (tmp_path / "p.pddl").write_text(format_problem(kb))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        problem = PDDLReader().parse_problem(str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"))
    assert {a.name for a in problem.actions} == {op.lower() for op in kb.operators}


def test_names_come_back_as_written():
    kb = read_dir(FIXTURES[[p.name for p in FIXTURES].index("blocks")])
    assert set(kb.operators) == {"pick-up", "put-down", "stack", "unstack"}
    assert set(kb.entities) == {"D", "B", "A", "C"}
    # the problem wrote (CLEAR C) for the domain's (clear ?x): resolved to the defined spelling
    assert {a.predicate for a in kb.task.init.atoms} == {"clear", "ontable", "handempty"}


def test_numbers_stay_as_written(pogostick_kb):
    value = dict((str(k), v) for k, v in pogostick_kb.task.init.values.items())["(world tree)"]
    assert value == 5 and isinstance(value, int)


def test_provenance_slots_meta_and_disabled_operators_survive(pogostick_kb):
    kb = pogostick_kb
    kb.slots.capacity.update(entity=4, action=2)
    kb.add_entity(Entity("axe", "physobj", constant=True, provenance="novelty:axe_to_break"))
    kb.add_entity(Entity("spare", "physobj", provenance="novelty:axe_to_break"))
    kb.fill_placeholder("entity", "axe", "diagnosis:axe_to_break")
    kb.add_action("approach tree", "initial")
    kb.slots.capacity["action"] = 2
    kb.fill_placeholder("action", "approach axe", "diagnosis:axe_to_break")
    kb.disable_operator("break", "learned:axe_to_break")
    learned = replace(kb.operators["craft_plank"], name="learned_plank_1", provenance="learned:axe_to_break")
    kb.add_operator(learned.with_meta(support=12, success_rate=0.99, first="approach {to}, break",
                                      keep="inventory plank 2, world tree 1"))
    text = format_domain(kb)
    assert ";;| (:action break" in text and ";;@ provenance operator learned_plank_1" in text
    again = round_trip(kb)
    assert again == kb, str(kb.diff(again))
    assert again.operators["learned_plank_1"].meta == OperatorMeta(support=12, success_rate=0.99,
                                                                   first="approach {to}, break",
                                                                   keep="inventory plank 2, world tree 1")


def test_unmodelled_sections_are_carried_through_verbatim():
    domain = """(define (domain d) (:requirements :strips :derived-predicates)
      (:predicates (p) (q))
      (:derived (q) (p))
      (:action a :parameters () :precondition (q) :effect (p)))"""
    kb = read(Source(domain), Source("(define (problem x) (:domain d) (:init (p)) (:goal (q)))"))
    assert [s.keyword for s in kb.raw_sections] == [":derived"]
    assert "(:derived (q) (p))" in format_domain(kb)
    assert round_trip(kb) == kb


def test_scale_effects_round_trip():
    domain = """(define (domain s) (:requirements :numeric-fluents) (:functions (v))
      (:action grow :parameters () :effect (and (scale-up (v) 2) (scale-down (v) 4))))"""
    kb = read(Source(domain), Source("(define (problem x) (:domain s) (:init (= (v) 1.5)) (:goal (> (v) 2)))"))
    assert round_trip(kb) == kb
    # both updates apply in turn: 1.5 * 2 / 4
    assert list(kb.apply("grow", (), kb.task.init).values.values()) == [0.75]
