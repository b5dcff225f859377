"""Recovery by experiments on held-out novelties (each domain folder's own ``novelties/``),
written past the edges the method was first built on: a requirement that is no power of two,
a tool made by a new action several steps away and needed held, a role moved in another
world, and a placing action whose true condition is spatial. Each from a real env run."""

from __future__ import annotations

import re

from kb_agent.agent import Agent, LearningBudget
from kb_agent.pddl import format_operator
from kb_agent.world import make_env


def recover(planner, domain: str, novelty: str, seed: int = 0):
    """One episode in the world before the novelty (the agent meets its actions there, as a
    run's first stage does), then one in the novelty's: (agent, env, the second's result)."""
    agent = Agent.from_domain(domain, method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    assert agent.run_episode(make_env(domain), seed=seed).success
    agent.enter_novelty(novelty)
    env = make_env(domain, [novelty])
    result = agent.run_episode(env, seed=seed)
    return agent, env, result


def novel(agent) -> list:
    """The records of what the agent learned in the novelty."""
    return [r for r in agent.records if r.label == agent.label]


def learned(agent, records) -> list:
    return [agent.kb.operators[n] for r in records for n in r.operators]


def test_a_requirement_three_times_the_kb_s_is_found_with_no_rl(planner):
    """The pogo stick now takes 3 rubber where the KB says 1 (and the rest as before): the
    amount search raises what the refused step consumes by 1, then 2, and the transition
    where it works shows the 3."""
    agent, env, result = recover(planner, "pogostick", "rubber_hungry_pogo")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))  # no RL step
    crafted = [op for op in learned(agent, novel(agent)) if op.meta.action == "craft_pogo_stick"]
    assert crafted and all("(>= (inventory rubber) 3)" in format_operator(op) for op in crafted)
    assert agent.run_episode(env, seed=1, learn=False).success  # the KB plans a fresh map


def test_a_tool_made_by_a_new_action_and_held_is_found_with_no_rl(planner):
    """The tap is now crafted only with a saw selected, and the saw is made by a new action
    at the table from planks and a stick: the new action is tried, and the refused step
    tried with each item it can hold, the saw made on the way by the planner."""
    agent, env, result = recover(planner, "pogostick", "saw_for_tap")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    tapping = [op for op in learned(agent, novel(agent)) if op.meta.action == "craft_tree_tap"]
    assert tapping and all("(holding saw)" in format_operator(op) for op in tapping)
    assert agent.run_episode(env, seed=1, learn=False).success


def test_a_role_moved_in_the_bakery_is_recovered_with_more_of_what_it_takes(planner):
    """No mill; a quern grinds, and takes 3 grain where the mill took 2: the role experiment
    is refused with 2 grain, and the amount search on it finds the 3."""
    agent, env, result = recover(planner, "bakery", "stone_quern")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    grinding = [op for op in learned(agent, novel(agent)) if op.meta.action == "grind"]
    assert grinding and all("(facing quern)" in format_operator(op) for op in grinding)
    assert all("(>= (inventory grain) 3)" in format_operator(op) for op in grinding)
    assert agent.run_episode(env, seed=1, learn=False).success


def test_no_learned_rule_tests_an_amount_of_the_map(planner):
    """A placing action works only on clear ground, which the KB cannot say; the map's counts
    (free cells, entities) differ between maps, so a rule may test them only for presence,
    never a threshold the states seen happened to share."""
    agent, _, _ = recover(planner, "pogostick", "build_table")
    rules = learned(agent, novel(agent))
    assert rules
    for op in rules:
        for bound in re.findall(r"\((?:>=|<=) \(world [^)]*\) (\d+)\)", format_operator(op)):
            assert bound in ("0", "1"), format_operator(op)


def test_a_kb_with_no_word_for_what_is_held_gets_one_and_learns_a_tool_held(planner):
    """The bakery's PDDL never says what is held, though the world documents it (``selected``):
    at first contact the KB adopts the detector's predicate for it, so baking that needs a peel
    selected (the peel carved from boards sawn from a birch log) is learned as such, with the
    select that gives it, no RL (without the word: a coincidence, 2 dough, was written back,
    and RL fell short: not recovered)."""
    agent, env, result = recover(planner, "bakery", "baker_peel")
    assert str(agent.kb.predicates["holding"].provenance) == "observed:initial"
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    baking = [op for op in learned(agent, novel(agent)) if op.meta.action == "bake"]
    assert baking and all("(holding peel)" in format_operator(op) for op in baking)
    assert any(op.meta.action == "select peel" for op in learned(agent, novel(agent)))
    assert agent.run_episode(env, seed=1, learn=False).success


def test_an_operator_whose_effects_give_rl_no_goal_is_still_revised_by_experiments(planner):
    """Flour is wholemeal now, kneaded (the rules learned say) with it selected. A select rule
    learned from one try had no condition on carrying the item; refused where none was carried
    (``not in inventory``), its effect, a thing held, is no count RL could aim at, and recovery
    had stopped there ("no learnable goal"), failing every episode after. The experiments and
    models come first: the refusal joins the evidence and the rule is learned again with it."""
    agent, env, result = recover(planner, "bakery", "wholemeal")
    assert result.success and all(r.steps == 0 for r in novel(agent))
    assert agent.run_episode(env, seed=1).success  # a second map: the refusal, learned from
    selecting = [op for op in agent.kb.enabled_operators() if op.meta.action == "select wholemeal"]
    # the refusal learned from: a rule with the carried condition (beside narrower ones, each
    # gated on what was held and faced where the selections the experiments made were seen)
    assert any("(>= (inventory wholemeal) 1)" in format_operator(op) for op in selecting)
    assert agent.run_episode(env, seed=2, learn=False).success


def test_swapped_actions_are_learned_with_no_rl(planner):
    """knead now bakes and bake kneads. The trial KB's plan from the dough the experiments
    made was the KB's own ``bake``, refused by the world; planned again, it was the same
    refusal until the experiments' steps ran out (3,051 env steps, RL, not recovered). A KB
    operator refused so leaves the trial for the rest of the impasse, and each action's
    new model is learned from its transitions."""
    agent, env, result = recover(planner, "bakery", "swapped_ovenwork")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    assert result.steps < 200, result.steps
    assert agent.run_episode(env, seed=1, learn=False).success


def test_models_that_plan_from_the_episode_start_are_kept_when_the_experiments_used_up_the_world(planner):
    """The tap takes 12 planks and 3 sticks, not 4 and 1. The amount search crafts the
    planks it needs and finds the amounts, but by then the trees it needed are felled: no
    plan from here, and RL was tried (500 steps, short) before the next episode planned the
    goal at once with the models. Models that plan it from where the episode began and where
    the operator failed are kept with no RL."""
    agent, env, result = recover(planner, "pogostick", "tap_of_twelve")
    assert novel(agent) and all(r.steps == 0 for r in novel(agent)), [(r.closed_by, r.steps) for r in novel(agent)]
    tapping = [op for op in learned(agent, novel(agent)) if op.meta.action == "craft_tree_tap"]
    assert tapping and all("(>= (inventory plank) 12)" in format_operator(op) for op in tapping)
    assert agent.run_episode(env, seed=1).success and all(r.steps == 0 for r in novel(agent))
    assert agent.run_episode(env, seed=2, learn=False).success


def test_a_held_condition_is_found_where_the_kb_has_no_operator_that_selects(planner):
    """Kneading needs the water selected, and the bakery KB has no operator that selects: the
    env's ``select X`` actions were never tried, so no experiment held anything (24 of them,
    then RL). As a last resort an action on a thing, never seen to do anything, is tried
    where it was not: ``select water`` with water carried shows what it does, and the knead
    after it what kneading needs."""
    agent, env, result = recover(planner, "bakery", "water_in_hand")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    kneading = [op for op in learned(agent, novel(agent)) if op.meta.action == "knead"]
    assert kneading and all("(holding water)" in format_operator(op) for op in kneading)
    assert not [op for op in learned(agent, novel(agent)) if op.meta.action in ("left", "right", "forward")]
    assert all(agent.run_episode(env, seed=seed).success for seed in (1, 2))  # the stage's other episodes
    assert all(r.steps == 0 for r in novel(agent)) and agent.run_episode(env, seed=3, learn=False).success


def test_a_role_moved_onto_an_entity_the_kb_knew_is_found_with_no_rl(planner):
    """No crafting table, nothing new on the map, and the trader is where the pogo stick is put
    together: no plan from the start, and the role experiments try the operator facing each
    entity the world has (nothing new came), the trader among them."""
    agent, env, result = recover(planner, "trading", "trader_assembles")
    assert result.success and novel(agent) and all(r.steps == 0 for r in novel(agent))
    crafted = [op for op in learned(agent, novel(agent)) if op.meta.action == "craft_pogo_stick"]
    assert crafted and all("(facing trader)" in format_operator(op) for op in crafted)
    assert agent.run_episode(env, seed=1, learn=False).success
