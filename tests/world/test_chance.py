"""Rules that fire by chance (`chance:` in a world or novelty file)."""

from __future__ import annotations

import pytest

from kb_agent.errors import KBAgentError
from kb_agent.world import make_env
from world_helpers import novelty_env

LUCK = """
name: fishing
description: Fishing facing free space catches a fish 3 times in 10.
world: pogostick
items: [fish]
actions: [fish]
rules:
  add:
    - name: catch
      action: fish
      chance: 0.3
      when: {facing: air}
      do: {inventory: {fish: 1}}
ground_truth:
  new_items: [fish]
  new_actions: [fish]
  added_rules: [catch]
  expected_failure: null
  failure_kind: none
"""


def casts(tmp_path, seed: int, n: int) -> list[bool]:
    env = novelty_env(tmp_path, "fishing", LUCK, max_steps=100_000)
    _, info = env.reset(seed=seed)
    fish = info["action_names"].index("fish")
    return [bool(env.step(fish)[4]["action_effect"]) for _ in range(n)]


def test_a_chance_rule_fires_at_its_rate_over_many_seeded_steps(tmp_path):
    caught = casts(tmp_path, seed=0, n=4_000)
    rate = sum(caught) / len(caught)
    assert abs(rate - 0.3) < 0.03, rate  # 4 standard deviations of a binomial(4000, 0.3) rate
    assert caught == casts(tmp_path, seed=0, n=4_000)  # the same seed draws the same
    assert caught != casts(tmp_path, seed=1, n=4_000)


def test_chance_rules_leave_the_maps_as_they_were(tmp_path):
    path = tmp_path / "fishing.yaml"
    path.write_text(LUCK)
    plain, lucky = make_env("pogostick"), make_env("pogostick", [path])
    for seed in range(5):
        assert plain.reset(seed=seed)[1]["world"] == lucky.reset(seed=seed)[1]["world"]
        assert plain.unwrapped._state.grid == lucky.unwrapped._state.grid


@pytest.mark.parametrize("chance", ["0", "1.5", "-0.2", "often"])
def test_a_chance_outside_0_1_is_refused_with_file_and_field(tmp_path, chance):
    path = tmp_path / "fishing.yaml"
    path.write_text(LUCK.replace("chance: 0.3", f"chance: {chance}"))
    with pytest.raises(KBAgentError) as err:
        make_env("pogostick", [path])
    assert "fishing.yaml" in str(err.value) and "chance" in str(err.value)
