"""Long learning runs (``make test-slow``): the paper's curriculum, measured end to end."""

from __future__ import annotations

import pytest

from kb_agent.experiments.curriculum import from_novelties
from kb_agent.pddl import read_dir
from kb_agent.world import load_novelty
from tests.agent.scoring import score
from kb_agent.experiments.runner import RunConfig, run_curriculum
from tests.conftest import POGOSTICK

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("method", ["rapid_her_tl", "rapid_dqn"])
def test_axe_to_break_reaches_099_over_100_evaluation_episodes(method, tmp_path):
    results = run_curriculum(from_novelties(POGOSTICK, ["axe_to_break"]),
                             RunConfig(method=method, eval_episodes=100, budget={"total_steps": 100_000}), tmp_path)
    assert results[-1].recovered and results[-1].eval_success >= 0.99


def test_axe_dynamite_fire_with_rapid_her_tl(tmp_path):
    """The issue's target: every stage at 0.99 over 100 evaluation episodes."""
    results = run_curriculum(from_novelties(POGOSTICK, ["axe_to_break", "dynamite", "fire"]),
                             RunConfig(method="rapid_her_tl", eval_episodes=100,
                                       budget={"total_steps": 400_000, "episode_steps": 60}), tmp_path)
    assert [r.eval_success >= 0.99 for r in results] == [True] * len(results), \
        [(r.stage, r.learning_steps, r.eval_success) for r in results]
    kb = read_dir(tmp_path / "knowledge" / "03_fire")
    for novelty in ("axe_to_break", "dynamite"):
        truth = load_novelty(novelty).ground_truth.learned_operator
        learned = [op for op in kb.operators.values() if op.provenance == f"learned:{novelty}"]
        assert learned and score(learned[0], truth)[1] == 1.0
