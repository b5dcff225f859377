"""Diagnosis of every shipped novelty, scored against its ground truth.

The agent never reads ground truth; these tests do, to score what it found: the failed
operator, and the entities, actions and states new to the KB.
"""

from __future__ import annotations

import pytest

from kb_agent.agent import Agent
from kb_agent.agent.diagnosis import diagnose
from kb_agent.agent.executors import ScriptedExecutor
from kb_agent.agent.session import Session
from kb_agent.agent.monitor import FailureKind
from kb_agent.kb import Provenance
from kb_agent.world import load_novelty, make_env
from tests.conftest import POGOSTICK

FAILING = ["axe_to_break", "dynamite", "fence", "rubber_tree", "scrape_planks", "swapped_crafts"]
STACKS = {"fire": ["dynamite", "fire"]}


def first_failure(agent: Agent, novelties: list[str], seed: int = 3):
    agent.meet(make_env(POGOSTICK).reset(seed=0)[1])  # the agent knows the world before the novelty
    session = Session(make_env(POGOSTICK, novelties), agent.detector)
    session.reset(seed=seed)
    for _ in range(6):
        failure, start_info = agent.execute(session, agent.plan(session.state))
        if failure is not None and failure.blocking:  # an extra effect alone (a used-up item deselected) goes on
            return failure, session.info
    pytest.fail(f"no operator failed with {novelties}")


def check_against_truth(report, truth) -> None:
    found = report.unknowns
    assert set(truth.new_entities) | set(truth.new_items) <= found.entities
    assert set(truth.new_actions) <= found.actions
    assert set(truth.new_states) <= found.states


@pytest.mark.parametrize("name", FAILING)
def test_diagnosis_finds_failed_operator_and_unknowns(name, planner):
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    failure, info = first_failure(agent, [name])
    truth = load_novelty(name).ground_truth
    assert failure.operator == truth.expected_failure
    report = diagnose(agent.kb, agent.detector, failure, info, label=name)
    check_against_truth(report, truth)
    assert report.failure.kind.value == truth.failure_kind
    # every unknown thing got a slot, with the novelty as provenance
    for entity in report.unknowns.entities:
        assert agent.kb.slots.index_of("entity", entity) is not None
        assert agent.kb.entities[entity].provenance == Provenance("novelty", name)
    for action in report.unknowns.actions:
        assert agent.kb.slots.index_of("action", action) is not None
    assert report.goal and "failed operator" in str(report)


def test_fire_is_diagnosed_when_the_blast_sets_the_table_on_fire(planner):
    """Stand in for the executor learned under `dynamite` with its known solution, then meet
    `fire`: crafting fails at the burning table and the new state is found."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    dynamite = load_novelty("dynamite").ground_truth
    agent.store.executors["craft_pogo_stick"] = ScriptedExecutor(agent.kb, "craft_pogo_stick", tuple(dynamite.solution))
    failure, info = first_failure(agent, STACKS["fire"])
    truth = load_novelty("fire").ground_truth
    assert failure.operator == truth.expected_failure
    report = diagnose(agent.kb, agent.detector, failure, info, label="fire")
    check_against_truth(report, truth)
    # the stand-in took actions that worked (the blast) before crafting did nothing
    assert report.failure.kind is FailureKind.MISSING_EFFECT
    assert agent.kb.slots.index_of("goal", "on_fire crafting_table") is not None


def test_an_unexpected_beneficial_effect_is_reported_not_blocking(planner):
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    result = agent.run_episode(make_env(POGOSTICK, ["double_logs"]), seed=1, learn=False)
    assert result.success
    kinds = {(f.operator, f.kind) for f in result.failures}
    assert ("break", FailureKind.UNEXPECTED_EFFECT) in kinds
    assert not any(f.blocking for f in result.failures)


def test_a_surprise_is_learned_from_only_where_surprises_are_asked_for(planner):
    """Learning on, a surprise revises the models; in a confirming episode (``surprises``
    off) it is replanned from, as learning off: what the episode is for is failures."""
    env = make_env(POGOSTICK, ["double_logs"])
    for surprises, learns in ((False, False), (True, True)):
        agent = Agent.from_domain(POGOSTICK, planner=planner)
        agent.enter_novelty("double_logs")
        result = agent.run_episode(env, seed=1, learn=True, surprises=surprises)
        assert result.success and ("break", FailureKind.UNEXPECTED_EFFECT) in {(f.operator, f.kind) for f in result.failures}
        assert bool(result.learned) is learns, result.learned


def test_new_entities_without_failure_are_still_seen(planner):
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    _, info = make_env(POGOSTICK, ["chest"]).reset(seed=0)
    assert agent.detector.unknowns(info).entities == {"chest"}
