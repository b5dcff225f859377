"""Property-based: random action sequences over every world never leave a count negative,
and entities appear or vanish only through a rule that had an effect, one cell at a time."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from world_helpers import WORLD_IDS, WORLDS, make

ENVS = {name: make(*world) for name, world in zip(WORLD_IDS, WORLDS)}


def snapshot(env):
    state = env.state
    return list(state.grid), state.agent, state.heading, list(state.inventory), state.selected, \
        dict(state.cell_states)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(world=st.sampled_from(WORLD_IDS), seed=st.integers(0, 2**16),
       actions=st.lists(st.integers(0, 10_000), min_size=1, max_size=120),
       start=st.dictionaries(st.sampled_from(["stick", "plank", "tree_log", "rubber", "tree_tap"]),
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
        assert all(count >= 0 for count in info["inventory"].values())
        assert sum(info["world"].values()) == size - 1
        assert after[0][after[1]] == env.world.free  # the agent stands on free space
        assert info["world"] == dict(zip(env.world.entity_names, _counts(env)))
        assert reward == (1.0 if terminated else 0.0) and info["is_success"] == terminated
        changed = [c for c in range(size) if before[0][c] != after[0][c]]
        if not info["action_effect"]:
            assert after == before, f"{info['action_names'][raw % env.action_space.n]} changed state"
        assert len(changed) <= 1  # only the faced cell may change
        if changed:
            assert changed[0] == env.geometry.front(after[1], after[2])
        if info["selected"] is not None:
            assert info["inventory"][info["selected"]] >= 1


def _counts(env):
    counts = [0] * len(env.world.entity_names)
    for kind in env.state.grid:
        counts[kind] += 1
    counts[env.world.free] -= 1
    return counts
