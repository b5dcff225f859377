"""Doubt experiments (kb_agent.agent.doubts), from a real env run."""

from __future__ import annotations

from kb_agent.agent import Agent, LearningBudget
from kb_agent.agent.doubts import next_doubt
from kb_agent.agent.sources import run_probe
from kb_agent.kb import Provenance
from kb_agent.world import make_env

TO_THE_WELL = ["approach tree", "break", "approach tree", "break", "craft_plank", "craft_plank", "craft_stick",
               "approach crafting_table", "craft_tree_tap", "select tree_tap", "approach sap_well", "draw_sap"]


def draw_sap_rules(inquiry):
    rules, trial = inquiry.models("", Provenance("observed", "sap_well"))
    return [r for r in rules if r.action == "draw_sap"], trial


def test_a_spurious_condition_is_removed_by_an_experiment(planner):
    """Sap is drawn once, with the tree tap selected (as a plan that taps trees leaves it),
    so the rule for draw_sap needs the tap held: the safe guess. The doubt experiment
    reaches the well with something else selected and draws again; the sap comes, and the
    rules learned next do not need the tap."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    agent.enter_novelty("sap_well")
    session = agent.start(make_env("pogostick", ["sap_well"]), seed=0)
    assert agent.adopt_unknowns(session.info, actions=True)  # the well and draw_sap get KB names
    for action in TO_THE_WELL:
        assert session.step(action) and session.info["action_effect"], (action, session.info["reason"])
    inquiry = agent.recovery.inquiry
    [rule], trial = draw_sap_rules(inquiry)
    assert sorted(map(str, rule.conditions)) == ["(facing sap_well)", "(holding tree_tap)"]

    doubt = next_doubt([rule], {"draw_sap"}, {"facing"}, set())
    assert doubt is not None and str(doubt.doubted) == "(holding tree_tap)"
    steps = session.steps
    run_probe(trial, doubt, session, planner, inquiry._follow)
    last = session.transitions[-1]
    assert last.action == "draw_sap" and last.effect and session.steps > steps  # it was taken, and worked
    assert "(holding tree_tap)" not in map(str, last.before.atoms)

    [rule], _ = draw_sap_rules(inquiry)
    assert [str(c) for c in rule.conditions] == ["(facing sap_well)"]


def test_a_context_whose_plan_is_longer_than_the_steps_left_is_out_of_reach(planner):
    """The same doubt with fewer env steps left than the plan to its context has steps: no
    step is taken, and the outcome says how far the context was (the inquiry then leaves it
    unmade, for an impasse with more steps left)."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    agent.enter_novelty("sap_well")
    session = agent.start(make_env("pogostick", ["sap_well"]), seed=0)
    assert agent.adopt_unknowns(session.info, actions=True)
    for action in TO_THE_WELL:
        assert session.step(action) and session.info["action_effect"], (action, session.info["reason"])
    inquiry = agent.recovery.inquiry
    [rule], trial = draw_sap_rules(inquiry)
    doubt = next_doubt([rule], {"draw_sap"}, {"facing"}, set())
    steps = session.steps
    outcome = run_probe(trial, doubt, session, planner, inquiry._follow, left=1)
    assert not outcome.reached and not outcome.planned and outcome.far >= 1 and session.steps == steps
    assert run_probe(trial, doubt, session, planner, inquiry._follow, left=50).reached
