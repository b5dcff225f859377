"""Maps of rooms side by side joined by doorways (`map.rooms`, or a novelty's `rooms:`)."""

from __future__ import annotations

import pytest

from kb_agent.errors import KBAgentError
from kb_agent.world import make_env

TWO_ROOMS = """
name: two_rooms
description: A wall splits the map into two rooms joined by a doorway{door_text}.
world: pogostick
{entities}rooms: {{count: {count}{door}}}
ground_truth:
  expected_failure: null
  failure_kind: none
"""


def novelty(tmp_path, count: int = 2, door: str | None = None):
    entities = f"entities:\n  {door}: {{glyph: 'D', color: [150, 90, 40]}}\n" if door else ""
    text = TWO_ROOMS.format(door_text=" with a door" if door else "", entities=entities, count=count,
                            door=f", door: {door}" if door else "")
    path = tmp_path / "two_rooms.yaml"
    path.write_text(text)
    return path


def rooms_reached(env, door: int | None = None) -> set[int]:
    """The rooms (by dividing walls crossed, from the left) with a cell the agent can walk to,
    doors open when ``door`` is given."""
    state, geometry, world = env.unwrapped._state, env.unwrapped.geometry, env.unwrapped.world
    grid = [world.free if kind == door else kind for kind in state.grid]
    marks = geometry.reachable(grid, state.agent, world.free)
    walls = wall_columns(env)
    return {sum(cell % geometry.width > col for col in walls) for cell, m in enumerate(marks) if m}


def wall_columns(env) -> list[int]:
    state, geometry, world = env.unwrapped._state, env.unwrapped.geometry, env.unwrapped.world
    width, height = geometry.width, geometry.height
    return [col for col in range(1, width - 1)
            if sum(state.grid[r * width + col] == world.border for r in range(1, height - 1)) >= height - 3]


@pytest.mark.parametrize("count", [2, 3])
def test_a_map_of_rooms_always_connects_its_rooms(tmp_path, count):
    env = make_env("pogostick", [novelty(tmp_path, count)])
    for seed in range(30):
        env.reset(seed=seed)
        assert len(wall_columns(env)) == count - 1  # the dividing walls are there
        assert rooms_reached(env) == set(range(count))  # and the agent walks into every room


def test_a_door_blocks_the_doorway_and_every_entity_is_reachable_through_it(tmp_path):
    env = make_env("pogostick", [novelty(tmp_path, 2, door="door")])
    door = env.unwrapped.world.entity_names.index("door")
    for seed in range(30):
        _, info = env.reset(seed=seed)
        assert info["world"]["door"] == 1
        assert len(rooms_reached(env)) == 1  # closed, the agent stays in its room
        assert rooms_reached(env, door) == {0, 1}  # open, it walks into both


def test_too_many_rooms_for_the_map_is_refused_with_file_and_field(tmp_path):
    with pytest.raises(KBAgentError) as err:
        make_env("pogostick", [novelty(tmp_path, 5)])
    assert "two_rooms.yaml" in str(err.value) and "rooms" in str(err.value)
