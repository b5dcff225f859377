"""Each shipped novelty's effect, shown by running it in the world."""

from __future__ import annotations

import pytest

from world_helpers import NOVELTIES, ROOT, make, shipped_novelty, with_requirements
from kb_agent.world import build_world


def start(novelties, **options):
    env = make("pogostick", novelties)
    _, info = env.reset(seed=0, options=options)
    return env, info


def act(env, name):
    return env.step(env.world.action_names.index(name))[-1]


@pytest.mark.parametrize("name", NOVELTIES)
def test_ground_truth_matches_the_patched_world(name):
    novelty = shipped_novelty(name)
    domain = ROOT / "domains" / novelty.world
    base, world = build_world(domain), build_world(domain, with_requirements(name))
    truth = novelty.ground_truth
    assert truth.new_entities == [e for e in world.entities if e not in base.entities and e in novelty.entities]
    assert set(truth.changed_entities) == set(novelty.entity_changes)
    assert truth.new_states == novelty.states
    assert truth.new_items == novelty.items and truth.new_actions == novelty.actions
    assert set(truth.added_rules) == {r.name for r in novelty.rules.add}
    assert set(truth.changed_rules) == set(novelty.rules.change)
    assert set(truth.removed_rules) == set(novelty.rules.remove)


def test_axe_to_break():
    env, _ = start(["axe_to_break"], facing="tree")
    info = act(env, "break")
    assert not info["action_effect"] and info["reason"] == "no rule applies"
    env, _ = start(["axe_to_break"], facing="tree", inventory={"axe": 1})
    assert not act(env, "break")["action_effect"]  # held but not selected
    env, _ = start(["axe_to_break"], facing="tree", inventory={"axe": 1}, selected="axe")
    info = act(env, "break")
    assert info["inventory"]["tree_log"] == 1 and info["facing"] == "air" and info["world"]["tree"] == 4
    env, _ = start(["axe_to_break"], facing="axe")
    info = act(env, "break")
    assert info["inventory"]["axe"] == 1 and info["world"]["axe"] == 0 and info["facing"] == "air"


def test_dynamite():
    ready = {"stick": 4, "plank": 2, "rubber": 1}
    env, _ = start(["dynamite"], facing="crafting_table", inventory=ready)
    assert not act(env, "craft_pogo_stick")["action_effect"]
    env, _ = start(["dynamite"], facing="crafting_table", inventory={**ready, "iron": 1})
    assert act(env, "craft_pogo_stick")["is_success"]
    env, _ = start(["dynamite"], facing="iron_ore", inventory={"dynamite": 1})
    assert not act(env, "blast")["action_effect"]  # not selected
    info = act(env, "select dynamite")
    info = act(env, "blast")
    assert info["inventory"]["iron"] == 4 and info["inventory"]["dynamite"] == 0
    assert info["selected"] is None and info["world"]["iron_ore"] == 1 and info["states"] == {}
    env, _ = start(["dynamite"], facing="dynamite")
    assert act(env, "break")["inventory"]["dynamite"] == 1


def test_fire_blast_burns_table_and_water_puts_it_out():
    stack = ["dynamite", "fire"]
    env, _ = start(stack, facing="iron_ore", inventory={"dynamite": 1}, selected="dynamite")
    assert act(env, "blast")["states"] == {"crafting_table": ["on_fire"]}
    burning = {"crafting_table": ["on_fire"]}
    ready = {"stick": 5, "plank": 6, "rubber": 1, "iron": 1}
    env, _ = start(stack, facing="crafting_table", inventory={**ready, "water": 4}, states=burning)
    assert not act(env, "craft_pogo_stick")["action_effect"]
    assert not act(env, "craft_tree_tap")["action_effect"]
    assert not act(env, "extinguish")["action_effect"]  # 4 units are not enough
    env, _ = start(stack, facing="crafting_table", inventory={**ready, "water": 5}, states=burning)
    info = act(env, "extinguish")
    assert info["states"] == {} and info["inventory"]["water"] == 0
    assert act(env, "craft_pogo_stick")["is_success"]


@pytest.mark.parametrize("bowl,cap", [(0, 1), (1, 5)])
def test_fire_water_capacity(bowl, cap):
    env, _ = start(["dynamite", "fire"], facing="water_tap", inventory={"bowl": bowl})
    effects = [act(env, "collect_water")["action_effect"] for _ in range(7)]
    assert effects == [True] * cap + [False] * (7 - cap)


def test_rubber_tree():
    env, _ = start(["rubber_tree"], facing="tree", inventory={"tree_tap": 1}, selected="tree_tap")
    assert not act(env, "extract_rubber")["action_effect"]
    env, _ = start(["rubber_tree"], facing="rubber_tree", inventory={"tree_tap": 1}, selected="tree_tap")
    info = act(env, "extract_rubber")
    assert info["inventory"]["rubber"] == 1 and info["world"]["rubber_tree"] == 2


def test_scrape_planks():
    env, _ = start(["scrape_planks"], inventory={"tree_log": 1})
    assert not act(env, "craft_plank")["action_effect"]
    assert act(env, "scrape")["inventory"] == {**dict.fromkeys(env.world.item_names, 0), "plank": 4}


def test_fence_rings_every_tree():
    for seed in range(20):
        env = make("pogostick", ["fence"])
        _, info = env.reset(seed=seed)
        state, geometry = env.state, env.geometry
        tree, free = env.world.entity_names.index("tree"), env.world.free
        for cell, kind in enumerate(state.grid):
            if kind == tree:
                assert all(state.grid[o] != free for _, o in geometry.neighbours[cell])
        assert act(env, "approach tree")["reason"] == "no path"
        assert act(env, "approach fence")["action_effect"]
        info = act(env, "break")
        assert info["facing"] == "air" and info["inventory"] == dict.fromkeys(env.world.item_names, 0)


def test_swapped_crafts():
    env, _ = start(["swapped_crafts"], inventory={"tree_log": 1})
    assert not act(env, "craft_plank")["action_effect"]
    assert act(env, "craft_stick")["inventory"]["plank"] == 4
    assert act(env, "craft_plank")["inventory"]["stick"] == 4


def test_double_logs():
    env, _ = start(["double_logs"], facing="tree")
    assert act(env, "break")["inventory"]["tree_log"] == 2


def test_chest():
    env, info = start(["chest"], facing="chest")
    assert info["world"]["chest"] == 1
    info = act(env, "break")
    assert (info["inventory"]["stick"], info["inventory"]["rubber"]) == (4, 1) and info["world"]["chest"] == 0


def test_novelties_stack_in_curriculum_order():
    env = make("pogostick", ["axe_to_break", "dynamite", "fire"])
    _, info = env.reset(seed=0)
    for name in ("axe", "iron_ore", "dynamite", "water_tap", "bowl"):
        assert f"approach {name}" in info["action_names"]
    assert {"blast", "collect_water", "extinguish"} <= set(info["action_names"])
