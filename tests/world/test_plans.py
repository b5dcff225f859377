"""The domains' PDDL plans, executed through env actions, reach the goal on every seed, and
the first three novelties make the pogostick plan fail at the operator their ground truth
names; each failure (of every novelty, in its own world) is recovered by the novelty's
short solution."""

from __future__ import annotations

import pytest

from world_helpers import NOVELTIES, TRADING_PLAN, executors, make, run_plan, shipped_novelty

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


# The plan ENHSP returned for domains/pottery.
POTTERY_PLAN = [
    ("approach", {"from": "air", "to": "clay_pit"}), ("dig", {}), ("dig", {}),
    ("approach", {"from": "clay_pit", "to": "tree"}), ("chop", {}),
    ("approach", {"from": "air", "to": "wheel"}), ("select", {"from": "air", "item": "wood"}), ("shape", {}),
    ("approach", {"from": "wheel", "to": "feldspar"}), ("grind", {}),
    ("approach", {"from": "feldspar", "to": "kiln"}), ("fire", {}), ("dip", {}),
]


# Each world's plan its novelties' ground truths are about.
PLANS = {"pogostick": POGOSTICK_PLAN, "trading": TRADING_PLAN, "bakery": BAKERY_PLAN, "pottery": POTTERY_PLAN}


@pytest.mark.parametrize("domain,plan", [("pogostick", POGOSTICK_PLAN),
                                         ("pogostick", ENHSP_POGOSTICK_PLAN),
                                         ("bakery", BAKERY_PLAN), ("trading", TRADING_PLAN),
                                         ("pottery", POTTERY_PLAN)],
                         ids=["hand", "enhsp", "bakery", "trading", "pottery"])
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
    assert shipped_novelty(novelties[-1]).ground_truth.expected_failure == expected or len(novelties) == 3
    env, mapping = make("pogostick", novelties), executors("pogostick")
    for seed in range(100):
        failed, info = run_plan(env, POGOSTICK_PLAN, mapping, seed)
        assert failed == expected, f"seed {seed}: expected {expected} to fail, {failed} did"
        assert info["reason"] == "no rule applies"


def step_named(env, name):
    names = env.unwrapped.world.action_names
    return env.step(names.index(name))


def open_behind(steps: int, radius: int):
    """Whether every cell within ``radius`` king moves of the cell ``steps`` behind the agent
    is free space (cells off the map are not)."""
    def holds(env) -> bool:
        state, geometry, free = env.unwrapped._state, env.unwrapped.geometry, env.unwrapped.world.free
        back = geometry.offsets[(state.heading + 2) % 4]
        row, col = divmod(state.agent + steps * back, geometry.width)
        return all(0 <= r < geometry.height and 0 <= c < geometry.width and
                   state.grid[r * geometry.width + c] == free
                   for r in range(row - radius, row + radius + 1) for c in range(col - radius, col + radius + 1))
    return holds


# Solutions that need room on the map, as their notes say: where it holds at the failure
# state, checked here, the solution works, and nowhere else.
NEEDS_ROOM = {
    "trade_at_arms_length": open_behind(1, 0),   # a free cell to step back into
    "crowded_saplings": open_behind(1, 1),       # free 3x3 around the cell behind
    "crowded_saplings_wide": open_behind(3, 2),  # free 5x5 around the cell 3 behind
    "sown_wheat": open_behind(1, 1),             # free 3x3 around the cell behind, to sow in
    "build_table": open_behind(1, 1),            # free 3x3 around the cell behind, for the table
    "rubber_saplings": open_behind(1, 0),        # a free cell behind to plant in
}
# Failures by chance: the plan may also succeed, and the solution, repeated, recovers.
BY_CHANCE = {"busy_trader", "wandering_trader"}
# Where the plan may also succeed: two_rooms where the agent's room holds all it needs,
# thorny_table where a tree the plan fells stood beside the table (its cell opens the ring of
# thorns), and the chance ones where the draws favour it (tests/world/test_trading.py checks
# how often).
SOME_MAPS = {"two_rooms", "thorny_table", *BY_CHANCE}


def replay(env, solution) -> str | None:
    """Carry out the solution's env actions up to the first without effect: it and why, or None."""
    for action in solution:
        info = step_named(env, action)[-1]
        if not info["action_effect"]:
            return f"{action} had no effect ({info['reason']})"
    return None


def replay_until_it_works(env, solution, tries: int = 30) -> bool:
    """The solution again and again (the same seed, the same draws) until its last step, the
    recovered one, has an effect; earlier steps may miss (a trader already in front)."""
    return any([step_named(env, action)[-1]["action_effect"] for action in solution][-1] for _ in range(tries))


@pytest.mark.parametrize("name", [n for n in NOVELTIES if shipped_novelty(n).ground_truth.expected_failure])
def test_solution_recovers_from_failure_state(name):
    """From where the plan fails, the ground truth's solution makes the failed step work
    (where the map has the room it needs; for a chance failure, repeated)."""
    novelty = shipped_novelty(name)
    stack = [*novelty.requires, name]
    plan, mapping = PLANS[novelty.world], executors(novelty.world)
    env, solution = make(novelty.world, stack), novelty.ground_truth.solution
    recovered = 0
    for seed in range(40):
        failed, info = run_plan(env, plan, mapping, seed)
        if failed is None and name in SOME_MAPS:
            continue
        assert failed == novelty.ground_truth.expected_failure, f"seed {seed}: {failed} failed"
        if name == "fire":  # get the iron first (dynamite's solution) so the blast sets the fire
            for action in shipped_novelty("dynamite").ground_truth.solution[:-2]:
                info = step_named(env, action)[-1]
            assert info["states"] == {"crafting_table": ["on_fire"]}
        if name in BY_CHANCE:
            assert replay_until_it_works(env, solution), f"seed {seed}: 30 tries of the solution failed"
            recovered += 1
            continue
        room = NEEDS_ROOM.get(name, lambda env: True)(env)
        missed = replay(env, solution)
        assert (missed is None) == room, f"seed {seed}: {missed or 'the solution worked without the room'}"
        recovered += room
    assert recovered >= 4  # never vacuous: the rarest, a 5x5 block free for a sapling, 5 of 40
