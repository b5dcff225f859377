"""Placing an item as an entity on the faced cell, with room around it (`clear_within`)."""

from __future__ import annotations

from world_helpers import novelty_env

PLANTING = """
name: planting
description: A sapling from the inventory can be planted on free ground with room around it.
world: pogostick
entities:
  sapling: {count: 0, glyph: "y", color: [60, 160, 60]}
items: [sapling]
actions: [plant]
rules:
  add:
    - name: plant_sapling
      action: plant
      when: {facing: air, at_least: {sapling: 1}, clear_within: 1}
      do: {faced: sapling, inventory: {sapling: -1}}
ground_truth:
  new_entities: [sapling]
  new_items: [sapling]
  new_actions: [plant]
  added_rules: [plant_sapling]
  expected_failure: null
  failure_kind: none
"""


def env_and_names(tmp_path):
    env = novelty_env(tmp_path, "planting", PLANTING)
    return env, env.unwrapped.world


def room_around(env, radius: int = 1) -> bool:
    state, world, geometry = env.unwrapped._state, env.unwrapped.world, env.unwrapped.geometry
    front = geometry.front(state.agent, state.heading)
    row, col = divmod(front, geometry.width)
    cells = [r * geometry.width + c for r in range(row - radius, row + radius + 1)
             for c in range(col - radius, col + radius + 1)]
    return all(c == state.agent or state.grid[c] == world.free for c in cells)


def step(env, name: str):
    return env.step(env.unwrapped.world.action_names.index(name))


def test_a_placed_entity_blocks_movement_and_is_seen_by_lidar(tmp_path):
    env, world = env_and_names(tmp_path)
    for seed in range(200):
        obs, info = env.reset(seed=seed, options={"inventory": {"sapling": 1}})
        if room_around(env):
            break
    else:
        raise AssertionError("no map of 200 with room in front of the agent")
    sapling = world.entity_names.index("sapling")
    assert obs["lidar"][0][sapling] == 0  # the forward beam sees no sapling yet
    obs, _, _, _, info = step(env, "plant")
    assert info["action_effect"] and info["inventory"].get("sapling", 0) == 0
    assert info["world"]["sapling"] == 1 and info["facing"] == "sapling"
    assert obs["lidar"][0][sapling] == 1  # one cell ahead, on the forward beam
    _, _, _, _, info = step(env, "forward")
    assert not info["action_effect"] and info["reason"] == "blocked"


def test_no_room_no_planting(tmp_path):
    env, _ = env_and_names(tmp_path)
    tried = 0
    for seed in range(200):
        _, info = env.reset(seed=seed, options={"inventory": {"sapling": 1}})
        if info["facing"] == "air" and not room_around(env):
            tried += 1
            _, _, _, _, info = step(env, "plant")
            assert not info["action_effect"] and info["inventory"]["sapling"] == 1
    assert tried > 0
