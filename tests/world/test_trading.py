"""The trading domain and its NovelGym-style novelties: the domain's PDDL plans with ENHSP and
its plan reaches the goal in the world; each novelty makes that plan fail where its ground
truth says (by chance ones at their rate), and does what its file says."""

from __future__ import annotations

from dataclasses import replace

import pytest

from world_helpers import ROOT, TRADING_PLAN, executors, make, run_plan, run_plan_steps, shipped_novelty
from kb_agent.kb import FluentRef
from kb_agent.pddl import read_dir
from kb_agent.planning import Planner, PlanStatus

TRADING = ROOT / "domains" / "trading"
MAPPING = executors("trading")


def as_steps(kb, plan) -> list[tuple[str, dict[str, str]]]:
    """A planner's plan as (operator, {param: arg}) steps for run_plan."""
    return [(op, {p.lstrip("?"): a for p, a in kb.operators[op].binding(args).items()}) for op, args in plan]


def kb_seeing(**world: int):
    """The trading KB with the world counts a new map shows (what the agent reads at reset)."""
    kb = read_dir(TRADING)
    values = {**kb.task.init.values, **{FluentRef("world", (name,)): n for name, n in world.items()}}
    kb.set_task(replace(kb.task, init=replace(kb.task.init, values=values)))
    return kb


def act(env, name: str) -> dict:
    return env.step(env.unwrapped.world.action_names.index(name))[-1]


# -- the domain -------------------------------------------------------------------------


def test_enhsp_plans_the_domain_and_its_plan_reaches_the_goal_on_100_seeds():
    kb = read_dir(TRADING)
    result = Planner(timeout=60).solve(kb)
    assert result.status is PlanStatus.SOLVED, result.message
    assert kb.validate_plan(result.as_pairs())
    plan, env = as_steps(kb, result.as_pairs()), make("trading")
    for seed in range(100):
        failed, info = run_plan(env, plan, MAPPING, seed)
        assert failed is None and info["is_success"], f"seed {seed}: {failed} failed ({info['reason']})"


def test_the_recorded_plan_is_a_plan_of_the_pddl():
    kb = read_dir(TRADING)
    assert kb.validate_plan([(op, tuple(args.values())) for op, args in TRADING_PLAN])


def test_the_pddl_says_what_a_new_map_holds():
    _, info = make("trading").reset(seed=0)
    kb = read_dir(TRADING)
    counts = {ref.args[0]: v for ref, v in kb.task.init.values.items() if ref.fluent == "world" and v}
    assert counts == {k: v for k, v in info["world"].items() if v} == \
        {"air": 93, "wall": 44, "tree": 4, "crafting_table": 1, "trader": 1}
    assert info["facing"] == "air" and not any(info["inventory"].values())


def test_a_felled_tree_leaves_a_sapling_that_grows_into_a_tree():
    env = make("trading")
    env.reset(seed=0, options={"facing": "tree"})
    info = act(env, "break")
    assert (info["inventory"]["tree_log"], info["inventory"]["sapling"], info["facing"]) == (1, 1, "air")
    info = act(env, "place_sapling")
    assert info["facing"] == "tree" and info["inventory"]["sapling"] == 0 and info["world"]["tree"] == 4
    assert not act(env, "place_sapling")["action_effect"]  # none left, and a tree in front


def test_the_trader_swaps_2_planks_for_a_rubber():
    env = make("trading")
    env.reset(seed=0, options={"facing": "trader", "inventory": {"plank": 3}})
    info = act(env, "trade")
    assert (info["inventory"]["plank"], info["inventory"]["rubber"]) == (1, 1)
    info = act(env, "trade")
    assert not info["action_effect"] and info["reason"] == "no rule applies"


# -- each novelty makes the plan fail where its ground truth says -----------------------

# novelty -> (the plan's step that fails: its index in TRADING_PLAN, the env's reason)
ALWAYS = {
    "trade_at_arms_length": (5, "no rule applies"),     # trade, beside the trader
    "trader_logs": (1, "no rule applies"),              # the first break
    "trader_logs_no_trees": (0, "none on the map"),     # approach tree
    "key_to_trade": (5, "no rule applies"),             # trade, no key
    "crowded_saplings": (7, "none on the map"),         # the second approach tree
    "crowded_saplings_wide": (7, "none on the map"),
}


@pytest.mark.parametrize("name", list(ALWAYS))
def test_the_plan_fails_where_the_ground_truth_says(name):
    index, reason = ALWAYS[name]
    assert TRADING_PLAN[index][0] == shipped_novelty(name).ground_truth.expected_failure
    env = make("trading", [name])
    for seed in range(100):
        failed, info = run_plan_steps(env, TRADING_PLAN, MAPPING, seed)
        assert (failed, info["reason"]) == (index, reason), f"seed {seed}"


def test_lucky_break_never_fails_and_gives_an_extra_log_one_break_in_five():
    env = make("trading", ["lucky_break"])
    extra = 0
    for seed in range(200):
        failed, info = run_plan(env, TRADING_PLAN, MAPPING, seed)
        assert failed is None and info["is_success"]
        extra += info["inventory"]["tree_log"] > 0  # 2 logs the plan did not expect, left over
    assert 0.25 < extra / 200 < 0.47  # 1 - 0.8 ** 2 = 0.36 of the episodes
    lucky = []
    for seed in range(2_000):  # one break each: every seed draws anew
        env.reset(seed=seed, options={"facing": "tree"})
        lucky.append(act(env, "break")["inventory"]["tree_log"] == 2)
    assert abs(sum(lucky) / len(lucky) - 0.2) < 0.036  # 4 standard deviations
    env.reset(seed=0, options={"facing": "tree"})
    assert act(env, "break")["inventory"]["sapling"] == 1  # the sapling as always


def test_busy_trader_fails_the_plan_half_the_time():
    env = make("trading", ["busy_trader"])
    failures = []
    for seed in range(200):
        failed, info = run_plan_steps(env, TRADING_PLAN, MAPPING, seed)
        assert failed in (None, 5), f"seed {seed}: step {failed} failed"
        assert failed is not None or info["is_success"]
        failures.append(failed == 5)
    assert abs(sum(failures) / len(failures) - 0.5) < 0.15
    traded = []
    for seed in range(2_000):
        env.reset(seed=seed, options={"facing": "trader", "inventory": {"plank": 2}})
        traded.append(act(env, "trade")["action_effect"])
    assert abs(sum(traded) / len(traded) - 0.5) < 0.045  # 4 standard deviations


def test_wandering_trader_walks_off_before_the_trade_on_most_seeds():
    env = make("trading", ["wandering_trader"])
    failures = []
    for seed in range(100):
        failed, info = run_plan_steps(env, TRADING_PLAN, MAPPING, seed)
        assert failed in (None, 5), f"seed {seed}: step {failed} failed ({info['reason']})"
        if failed is not None:  # it had walked off: the agent faced what stood behind it
            assert info["reason"] == "nothing to trade"
        failures.append(failed == 5)
    assert 0.5 < sum(failures) / len(failures) < 0.9  # it stays with chance 1 / (free neighbours + 1)
    again = [run_plan(env, TRADING_PLAN, MAPPING, 7) for _ in range(2)]
    assert again[0][0] == again[1][0] and again[0][1] == again[1][1]  # the same seed, the same walk


def reachable(env, door: bool = False) -> dict[str, int]:
    """Entities of each type the agent can walk up to (through open doors when ``door``)."""
    state, geometry, world = env.unwrapped._state, env.unwrapped.geometry, env.unwrapped.world
    closed = world.entity_names.index("door")
    grid = [world.free if door and kind == closed else kind for kind in state.grid]
    marks = geometry.reachable(grid, state.agent, world.free)
    counts: dict[str, int] = {}
    for cell, kind in enumerate(grid):
        if kind not in (world.free, world.border) and any(marks[o] for _, o in geometry.neighbours[cell]):
            counts[world.entity_names[kind]] = counts.get(world.entity_names[kind], 0) + 1
    return counts


def test_two_rooms_fail_the_plan_exactly_where_it_needs_the_other_room():
    env = make("trading", ["two_rooms"])
    failures = 0
    for seed in range(100):
        env.reset(seed=seed)
        here = reachable(env)
        enough = here.get("tree", 0) >= 2 and here.get("crafting_table") and here.get("trader")
        failed, info = run_plan_steps(env, TRADING_PLAN, MAPPING, seed)
        if enough:
            assert failed is None and info["is_success"], f"seed {seed}"
        else:
            assert TRADING_PLAN[failed][0] == "approach" and info["reason"] == "no path", f"seed {seed}"
            failures += 1
    assert 20 < failures < 100


def test_two_rooms_always_connect_through_the_opened_door():
    env = make("trading", ["two_rooms"])
    solution = shipped_novelty("two_rooms").ground_truth.solution
    for seed in range(40):
        _, info = env.reset(seed=seed)
        assert info["world"]["door"] == 1 and info["world"]["wall"] == 44 + 9  # the dividing wall
        assert reachable(env)["door"] == 1  # the agent's room leads to the door
        assert reachable(env, door=True) == {"tree": 4, "crafting_table": 1, "trader": 1}  # and through it
        failed, info = run_plan_steps(env, TRADING_PLAN, MAPPING, seed)
        if failed is None:
            continue
        for action in solution:
            assert act(env, action)["action_effect"], f"seed {seed}: {action}"
        info = act(env, "left")
        assert info["world"]["door"] == 0  # the door is gone, and all that stands is in reach
        assert reachable(env) == {k: info["world"][k] for k in ("tree", "crafting_table", "trader") if info["world"][k]}
        _, args = TRADING_PLAN[failed]
        assert act(env, f"approach {args['to']}")["action_effect"], f"seed {seed}: the failed approach"


# -- what each novelty does -------------------------------------------------------------


def test_trader_logs_every_second_interaction():
    env = make("trading", ["trader_logs"])
    env.reset(seed=0, options={"facing": "tree"})
    info = act(env, "break")
    assert not info["action_effect"] and info["world"]["tree"] == 4
    env.reset(seed=0, options={"facing": "trader"})
    seen = [(i["inventory"]["tree_log"], i["states"]) for i in (act(env, "interact") for _ in range(4))]
    greeted = {"trader": ["greeted"]}
    assert seen == [(0, greeted), (2, {}), (2, greeted), (4, {})]
    env.reset(seed=0, options={"facing": "air"})
    assert not act(env, "interact")["action_effect"]  # only facing the trader


def test_trader_logs_no_trees_has_no_trees_and_no_plan_from_the_start():
    env = make("trading", ["trader_logs_no_trees"])
    for seed in range(10):
        _, info = env.reset(seed=seed)
        assert info["world"]["tree"] == 0
    assert Planner(timeout=60).solve(kb_seeing(tree=0, air=97)).status is PlanStatus.UNSOLVABLE


def test_key_to_trade_needs_the_key_and_keeps_it():
    env = make("trading", ["key_to_trade"])
    env.reset(seed=0, options={"facing": "chest"})
    info = act(env, "break")
    assert info["inventory"]["key"] == 1 and info["world"]["chest"] == 0 and info["facing"] == "air"
    env.reset(seed=0, options={"facing": "trader", "inventory": {"plank": 4, "key": 1}})
    info = act(env, "trade")
    assert (info["inventory"]["rubber"], info["inventory"]["key"]) == (1, 1)
    assert act(env, "trade")["inventory"]["rubber"] == 2


@pytest.mark.parametrize("name,radius", [("crowded_saplings", 1), ("crowded_saplings_wide", 2)])
def test_crowded_saplings_are_planted_only_with_room_all_round(name, radius):
    env = make("trading", [name])
    geometry, free = env.unwrapped.geometry, env.unwrapped.world.free
    planted = []
    for seed in range(300):
        _, info = env.reset(seed=seed, options={"inventory": {"sapling": 1}})
        assert info["world"]["tree"] == 1
        if info["facing"] != "air":
            continue
        state = env.unwrapped._state
        row, col = divmod(geometry.front(state.agent, state.heading), geometry.width)
        room = all(0 <= r < geometry.height and 0 <= c < geometry.width and
                   state.grid[r * geometry.width + c] == free
                   for r in range(row - radius, row + radius + 1) for c in range(col - radius, col + radius + 1))
        info = act(env, "place_sapling")
        assert info["action_effect"] == room, seed
        planted.append(room)
    assert 0 < sum(planted) < len(planted)


def test_crowded_saplings_still_leave_the_kb_a_plan_through_a_sapling():
    """With 1 tree the KB plans to plant the felled tree's sapling and fell it again."""
    kb = kb_seeing(tree=1, air=96)
    result = Planner(timeout=60).solve(kb)
    assert result.status is PlanStatus.SOLVED, result.message
    assert "place_sapling" in [step.operator for step in result.plan]
