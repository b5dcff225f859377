"""Actions that work at a distance (`when: {within: d}`)."""

from __future__ import annotations

import pytest

from kb_agent.errors import KBAgentError
from kb_agent.world import make_env
from world_helpers import novelty_env

TRADER = """
name: trader
description: A trader gives 4 planks for a log to an agent within 2 steps of it.
world: pogostick
entities:
  trader: {count: 1, glyph: "T", color: [200, 60, 200]}
actions: [trade]
rules:
  add:
    - name: trade_log
      action: trade
      when: {facing: trader, within: 2, at_least: {tree_log: 1}}
      do: {inventory: {tree_log: -1, plank: 4}}
ground_truth:
  new_entities: [trader]
  new_actions: [trade]
  added_rules: [trade_log]
  expected_failure: null
  failure_kind: none
"""


def test_a_rule_within_a_distance_works_there_and_not_further(tmp_path):
    env = novelty_env(tmp_path, "trader", TRADER)
    world, geometry = env.unwrapped.world, env.unwrapped.geometry
    trader, trade = world.entity_names.index("trader"), world.action_names.index("trade")
    seen = set()
    for seed in range(300):
        env.reset(seed=seed, options={"inventory": {"tree_log": 1}})
        state = env.unwrapped._state
        (ar, ac), (tr, tc) = divmod(state.agent, geometry.width), divmod(state.grid.index(trader), geometry.width)
        distance = abs(ar - tr) + abs(ac - tc)
        info = env.step(trade)[4]
        assert info["action_effect"] == (distance <= 2), (seed, distance)
        seen.add(distance <= 2)
    assert seen == {True, False}


@pytest.mark.parametrize("change,field", [("when: {facing: trader, within: 2, at_least: {tree_log: 1}}",
                                           None),
                                          ("when: {within: 2, at_least: {tree_log: 1}}", "within"),
                                          ("when: {facing: trader, within: 0}", "within")])
def test_a_distance_rule_must_say_what_it_is_near(tmp_path, change, field):
    path = tmp_path / "trader.yaml"
    path.write_text(TRADER.replace("when: {facing: trader, within: 2, at_least: {tree_log: 1}}", change))
    if field is None:
        make_env("pogostick", [path])
        return
    with pytest.raises(KBAgentError) as err:
        make_env("pogostick", [path])
    assert "trader.yaml" in str(err.value) and field in str(err.value)


ARMS_LENGTH = TRADER.replace("within: 2,", "within: 3, beyond: 1,")


def test_a_rule_beyond_a_distance_needs_nothing_closer(tmp_path):
    """`beyond: 1` with `within: 3`: a trader 2 or 3 steps away, none beside the agent."""
    env = novelty_env(tmp_path, "trader", ARMS_LENGTH)
    world, geometry = env.unwrapped.world, env.unwrapped.geometry
    trader, trade = world.entity_names.index("trader"), world.action_names.index("trade")
    seen = set()
    for seed in range(400):
        env.reset(seed=seed, options={"inventory": {"tree_log": 1}})
        state = env.unwrapped._state
        (ar, ac), (tr, tc) = divmod(state.agent, geometry.width), divmod(state.grid.index(trader), geometry.width)
        distance = abs(ar - tr) + abs(ac - tc)
        info = env.step(trade)[4]
        assert info["action_effect"] == (1 < distance <= 3), (seed, distance)
        seen.add(distance if distance <= 3 else 4)
    assert seen == {1, 2, 3, 4}  # beside, in the band (both ends) and too far all met


def test_the_shipped_arms_length_trade_needs_exactly_two_steps():
    env = make_env("trading", ["trade_at_arms_length"])
    world, geometry = env.unwrapped.world, env.unwrapped.geometry
    trader, trade = world.entity_names.index("trader"), world.action_names.index("trade")
    env.reset(seed=0, options={"inventory": {"plank": 2}})
    assert env.step(world.action_names.index("approach trader"))[4]["action_effect"]
    state = env.unwrapped._state
    assert state.grid[geometry.front(state.agent, state.heading)] == trader  # beside it, facing it
    info = env.step(trade)[4]
    assert not info["action_effect"] and info["reason"] == "no rule applies"
    traded = []
    for seed in range(200):  # from any cell 2 steps away, facing anywhere
        env.reset(seed=seed, options={"inventory": {"plank": 2}})
        state = env.unwrapped._state
        (ar, ac), (tr, tc) = divmod(state.agent, geometry.width), divmod(state.grid.index(trader), geometry.width)
        traded.append(env.step(trade)[4]["action_effect"])
        assert traded[-1] == (abs(ar - tr) + abs(ac - tc) == 2), seed
    assert 0 < sum(traded) < len(traded)


@pytest.mark.parametrize("when,message", [("{facing: trader, beyond: 1}", "under when.within"),
                                          ("{facing: trader, within: 2, beyond: 2}", "less than within"),
                                          ("{facing: trader, within: 2, beyond: 0}", "greater than or equal")])
def test_beyond_needs_a_larger_within(tmp_path, when, message):
    path = tmp_path / "trader.yaml"
    path.write_text(TRADER.replace("{facing: trader, within: 2, at_least: {tree_log: 1}}", when))
    with pytest.raises(KBAgentError) as err:
        make_env("pogostick", [path])
    assert "trader.yaml" in str(err.value) and "beyond" in str(err.value) and message in str(err.value)
