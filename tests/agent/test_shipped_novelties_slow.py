"""Every shipped novelty, alone and all stacked, runs through with the default method.

A run must end cleanly (no crash in the agent or the writer, as the fence novelty once
caused with an observed rule for a multi-word action) and write knowledge that reads back.
"""

from __future__ import annotations

import pytest

from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, run_curriculum
from kb_agent.pddl import read_dir
from kb_agent.resources import shipped_novelties
from kb_agent.world import load_novelty

STACKED = ["axe_to_break", "dynamite", "fire", "rubber_tree", "scrape_planks", "fence"]


def _alone(name: str) -> list[str]:
    """A novelty with what it requires before it (fire stacks on dynamite)."""
    return [*load_novelty(name).requires, name]


def _check(tmp_path, novelties: list[str], budget: int):
    config = RunConfig(eval_episodes=20, budget={"total_steps": budget})
    domain = load_novelty(novelties[-1]).world  # each novelty in the world it patches
    results = run_curriculum(from_novelties(domain, novelties), config, tmp_path)
    assert [r.stage for r in results] == ["initial", *novelties]
    for r in results:
        read_dir(tmp_path / "knowledge" / f"{r.index:02d}_{r.stage}")  # what was written reads back
    return results


@pytest.mark.slow
@pytest.mark.parametrize("name", shipped_novelties())
def test_each_shipped_novelty_alone(tmp_path, name):
    _check(tmp_path, _alone(name), budget=60_000)


@pytest.mark.slow
def test_the_shipped_novelties_stacked(tmp_path):
    _check(tmp_path, STACKED, budget=100_000)
