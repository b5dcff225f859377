"""Property-based: random action sequences over every world never leave a count negative,
and entities appear or vanish only through a rule that had an effect, one cell at a time;
where entities walk by themselves (`moves`), after the action each steps onto a free
neighbouring cell or stays, and nothing else changes."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from world_helpers import WORLD_IDS, WORLDS, make

ENVS = {name: make(*world) for name, world in zip(WORLD_IDS, WORLDS)}


def snapshot(env):
    state = env.state
    return list(state.grid), state.agent, state.heading, list(state.inventory), state.selected, \
        dict(state.cell_states)


def spy_on_moves(env) -> list:
    """Record the state of every step just before the movers move (the action's own outcome)."""
    seen, move = [], env._move

    def spied(state):
        seen.append(snapshot(env))
        move(state)
    env._move = spied
    return seen


BEFORE_MOVES = {name: spy_on_moves(env) for name, env in ENVS.items() if env.world.movers}


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(world=st.sampled_from(WORLD_IDS), seed=st.integers(0, 2**16),
       actions=st.lists(st.integers(0, 10_000), min_size=1, max_size=120),
       start=st.dictionaries(st.sampled_from(["stick", "plank", "tree_log", "rubber", "tree_tap", "sapling"]),
                             st.integers(0, 6), max_size=3))
def test_random_actions_keep_invariants(world, seed, actions, start):
    env = ENVS[world]
    items = [i for i in start if i in env.world.item_names]
    _, info = env.reset(seed=seed, options={"inventory": {i: start[i] for i in items}})
    size = env.geometry.width * env.geometry.height
    for raw in actions:
        before = snapshot(env)
        _, reward, terminated, _, info = env.step(raw % env.action_space.n)
        after = snapshot(env)
        if world in BEFORE_MOVES:
            acted = BEFORE_MOVES[world].pop()
            _check_moves(env, acted, after)
        else:
            acted = after
        assert all(count >= 0 for count in info["inventory"].values())
        assert sum(info["world"].values()) == size - 1
        assert after[0][after[1]] == env.world.free  # the agent stands on free space
        assert info["world"] == dict(zip(env.world.entity_names, _counts(env)))
        assert reward == (1.0 if terminated else 0.0) and info["is_success"] == terminated
        changed = [c for c in range(size) if before[0][c] != acted[0][c]]
        if not info["action_effect"]:
            assert acted == before, f"{info['action_names'][raw % env.action_space.n]} changed state"
        assert len(changed) <= 1  # only the faced cell may change
        if changed:
            assert changed[0] == env.geometry.front(acted[1], acted[2])
        if info["selected"] is not None:
            assert info["inventory"][info["selected"]] >= 1


def _check_moves(env, acted, after):
    """From the action's outcome to the step's end only movers moved: each onto a free
    neighbouring cell, not the agent's, with its states; the agent and its holdings stay."""
    assert acted[1:5] == after[1:5]
    grid, moved, free = acted[0], after[0], env.world.free
    left = [c for c in range(len(grid)) if grid[c] != moved[c] and moved[c] == free]
    entered = [c for c in range(len(grid)) if grid[c] != moved[c] and moved[c] != free]
    assert len(left) == len(entered) and all(grid[c] == free and c != after[1] for c in entered)
    assert all(grid[c] in env.world.movers for c in left)
    for cell in entered:
        assert any(grid[o] == moved[cell] and o in left for _, o in env.geometry.neighbours[cell])
    assert sorted(acted[5].values()) == sorted(after[5].values())


def _counts(env):
    counts = [0] * len(env.world.entity_names)
    for kind in env.state.grid:
        counts[kind] += 1
    counts[env.world.free] -= 1
    return counts
