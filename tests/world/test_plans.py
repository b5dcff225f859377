"""The domains' PDDL plans, executed through env actions, reach the goal on every seed, and
the first three novelties make the pogostick plan fail at the operator their ground truth
names; each failure is recovered by the novelty's short solution."""

from __future__ import annotations

import pytest

from world_helpers import NOVELTIES, executors, make, run_plan
from kb_agent.world import load_novelty

AIR, TREE, TABLE = {"from": "air", "to": "tree"}, "tree", "crafting_table"

# Worked out by hand from domains/pogostick/domain.pddl: 3 logs -> 12 planks, 2 x sticks,
# tree tap at the table, rubber from a tree, pogo stick at the table.
POGOSTICK_PLAN = [
    ("approach", AIR), ("break", {}), ("craft_plank", {}),
    ("approach", AIR), ("break", {}), ("craft_plank", {}),
    ("approach", AIR), ("break", {}), ("craft_plank", {}),
    ("craft_stick", {}), ("craft_stick", {}),
    ("approach", {"from": "air", "to": TABLE}), ("craft_tree_tap", {}),
    ("select", {"from": "air", "item": "tree_tap"}),
    ("approach", {"from": TABLE, "to": TREE}), ("extract_rubber", {}),
    ("approach", {"from": TREE, "to": TABLE}), ("craft_pogo_stick", {}),
]

# The plan ENHSP returned for domains/pogostick (different order, extracts twice).
ENHSP_POGOSTICK_PLAN = [
    ("approach", AIR), ("break", {}), ("craft_plank", {}), ("approach", AIR),
    ("craft_stick", {}), ("break", {}), ("approach", {"from": "air", "to": TABLE}),
    ("craft_plank", {}), ("craft_tree_tap", {}), ("select", {"from": "air", "item": "tree_tap"}),
    ("approach", {"from": TABLE, "to": TREE}), ("extract_rubber", {}), ("extract_rubber", {}),
    ("break", {}), ("approach", {"from": "air", "to": TABLE}), ("craft_plank", {}),
    ("craft_stick", {}), ("craft_pogo_stick", {}),
]

# The plan ENHSP returned for domains/bakery.
BAKERY_PLAN = [
    ("approach", {"from": "air", "to": "well"}), ("draw_water", {}),
    ("approach", {"from": "well", "to": "wheat"}), ("harvest", {}),
    ("approach", {"from": "air", "to": "mill"}), ("grind", {}),
    ("approach", {"from": "mill", "to": "wheat"}), ("harvest", {}),
    ("approach", {"from": "air", "to": "mill"}), ("grind", {}),
    ("approach", {"from": "mill", "to": "oven"}), ("knead", {}), ("bake", {}),
]


@pytest.mark.parametrize("domain,plan", [("pogostick", POGOSTICK_PLAN),
                                         ("pogostick", ENHSP_POGOSTICK_PLAN),
                                         ("bakery", BAKERY_PLAN)], ids=["hand", "enhsp", "bakery"])
def test_plan_reaches_goal_on_100_seeds(domain, plan):
    env, mapping = make(domain), executors(domain)
    for seed in range(100):
        failed, info = run_plan(env, plan, mapping, seed)
        assert failed is None, f"seed {seed}: {failed} failed ({info['reason']})"
        assert info["is_success"], f"seed {seed}: plan ended without the goal"


@pytest.mark.parametrize("novelties,expected", [
    (["axe_to_break"], "break"), (["dynamite"], "craft_pogo_stick"),
    (["dynamite", "fire"], "craft_pogo_stick"), (["axe_to_break", "dynamite", "fire"], "break")])
def test_first_novelties_fail_at_expected_operator(novelties, expected):
    assert load_novelty(novelties[-1]).ground_truth.expected_failure == expected or len(novelties) == 3
    env, mapping = make("pogostick", novelties), executors("pogostick")
    for seed in range(100):
        failed, info = run_plan(env, POGOSTICK_PLAN, mapping, seed)
        assert failed == expected, f"seed {seed}: expected {expected} to fail, {failed} did"
        assert info["reason"] == "no rule applies"


def step_named(env, name):
    names = env.unwrapped.world.action_names
    return env.step(names.index(name))


@pytest.mark.parametrize("name", [n for n in NOVELTIES if load_novelty(n).ground_truth.expected_failure])
def test_solution_recovers_from_failure_state(name):
    """From where the plan fails, the ground truth's solution makes the failed step work."""
    novelty = load_novelty(name)
    stack = [*novelty.requires, name]
    env, mapping = make("pogostick", stack), executors("pogostick")
    for seed in range(20):
        failed, info = run_plan(env, POGOSTICK_PLAN, mapping, seed)
        assert failed == novelty.ground_truth.expected_failure
        if name == "fire":  # get the iron first (dynamite's solution) so the blast sets the fire
            for action in load_novelty("dynamite").ground_truth.solution[:-2]:
                info = step_named(env, action)[-1]
            assert info["states"] == {"crafting_table": ["on_fire"]}
        for action in novelty.ground_truth.solution:
            info = step_named(env, action)[-1]
            assert info["action_effect"], f"seed {seed}: {action} had no effect ({info['reason']})"
