"""Entities that move by themselves (`moves: random_walk`)."""

from __future__ import annotations

from kb_agent.world import make_env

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


def test_a_mover_never_walks_through_walls_or_things(tmp_path):
    path = tmp_path / "wanderer.yaml"
    path.write_text(WANDERER)
    env = make_env("pogostick", [path], max_steps=10_000)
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
