"""Entities that move by themselves (`moves: random_walk`), new ones or existing ones a
novelty sets walking (`entity_changes`)."""

from __future__ import annotations

import pytest
import yaml

from kb_agent.errors import KBAgentError
from kb_agent.world import build_world, make_env

WANDERER = """
name: wanderer
description: A trader walks at random.
world: pogostick
entities:
  trader: {count: 1, moves: random_walk, glyph: "T", color: [200, 60, 200]}
ground_truth:
  new_entities: [trader]
  expected_failure: null
  failure_kind: none
"""


def wanderer(tmp_path):
    path = tmp_path / "wanderer.yaml"
    path.write_text(WANDERER)
    return "pogostick", [path]


@pytest.mark.parametrize("world", [wanderer, lambda _: ("trading", ["wandering_trader"])],
                         ids=["new entity", "trading+wandering_trader"])
def test_a_mover_never_walks_through_walls_or_things(tmp_path, world):
    env = make_env(*world(tmp_path), max_steps=10_000)
    env.reset(seed=3)
    world, state = env.unwrapped.world, env.unwrapped._state
    trader = world.entity_names.index("trader")
    left = world.action_names.index("left")
    cells = []
    for _ in range(2_000):
        before = list(state.grid)
        at = before.index(trader)
        env.step(left)  # the agent only turns: whatever moves is the trader
        now = state.grid.index(trader)
        cells.append(now)
        changed = [c for c in range(len(before)) if before[c] != state.grid[c]]
        assert changed in ([], sorted([at, now]))  # nothing but the trader changed place
        if now != at:
            assert before[now] == world.free and now != state.agent  # onto free ground only
            assert now in [c for _, c in env.unwrapped.geometry.neighbours[at]]  # one step
        assert state.grid.count(trader) == 1 and state.counts[trader] == 1
    assert len(set(cells)) > 5  # it does walk


def test_movers_leave_a_world_without_them_as_it_was():
    env = make_env("pogostick")
    env.reset(seed=0)
    grid = list(env.unwrapped._state.grid)
    for _ in range(100):
        env.step(env.unwrapped.world.action_names.index("left"))
    assert env.unwrapped._state.grid == grid


def test_a_novelty_changes_an_existing_entity_type_and_only_what_it_names():
    base, walking = build_world("trading"), build_world("trading", ["wandering_trader"])
    assert base.entities["trader"].moves is None and walking.entities["trader"].moves == "random_walk"
    assert walking.entities["trader"].model_dump(exclude={"moves"}) == base.entities["trader"].model_dump(exclude={"moves"})
    assert {n: e for n, e in walking.entities.items() if n != "trader"} == \
        {n: e for n, e in base.entities.items() if n != "trader"}
    plain, moving = make_env("trading"), make_env("trading", ["wandering_trader"])
    for seed in range(5):  # the same maps: moves draw from the chance stream
        assert plain.reset(seed=seed)[1]["world"] == moving.reset(seed=seed)[1]["world"]
        assert plain.unwrapped._state.grid == moving.unwrapped._state.grid


def change(tmp_path, entity_changes: dict, **more):
    path = tmp_path / "changes.yaml"
    path.write_text(yaml.safe_dump({"name": "changes", "world": "trading", "entity_changes": entity_changes,
                                    "ground_truth": {"changed_entities": list(entity_changes)}, **more}))
    return path


def test_null_puts_the_default_back(tmp_path):
    still = build_world("trading", ["wandering_trader", change(tmp_path, {"trader": {"moves": None}})])
    assert still.entities["trader"].moves is None
    world = build_world("trading", [change(tmp_path, {"trader": {"count": 3, "glyph": "t"}})])
    assert (world.entities["trader"].count, world.entities["trader"].glyph) == (3, "t")


@pytest.mark.parametrize("changes,more,field,message", [
    ({"dragon": {"moves": "random_walk"}}, {}, "entity_changes.dragon", "unknown entity type 'dragon'"),
    ({"trader": {"moves": "fly"}}, {}, "entity_changes.trader.moves", "random_walk"),
    ({"trader": {}}, {}, "entity_changes.trader", "at least one field"),
    ({"trader": {"count": 2}}, {"counts": {"trader": 3}}, "entity_changes.trader.count", "give it once"),
    ({"air": {"moves": "random_walk"}}, {}, "entities.air", "stays where the map puts it"),
    ({"tree": {"near": "dragon"}}, {}, "entities.tree.near", "expected one of the entity types"),
])
def test_bad_entity_changes_are_refused_with_file_and_field(tmp_path, changes, more, field, message):
    path = change(tmp_path, changes, **more)
    with pytest.raises(KBAgentError) as err:
        build_world("trading", [path])
    assert err.value.file == str(path) and err.value.field == field and message in err.value.message, str(err.value)
