"""Long learning runs (``make test-slow``): the paper's curriculum, measured end to end."""

from __future__ import annotations

import pytest

from kb_agent.agent import Agent
from kb_agent.experiments.curriculum import from_novelties
from kb_agent.pddl import read_dir
from kb_agent.world import load_novelty, make_env
from tests.agent.scoring import score
from kb_agent.experiments.runner import RunConfig, run_curriculum
from tests.conftest import POGOSTICK

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("method", ["rapid_her_tl", "rapid_dqn"])
def test_axe_to_break_reaches_099_over_100_evaluation_episodes(method, tmp_path):
    results = run_curriculum(from_novelties(POGOSTICK, ["axe_to_break"]),
                             RunConfig(method=method, eval_episodes=100, budget={"total_steps": 100_000}), tmp_path)
    assert results[-1].recovered and results[-1].eval_success >= 0.99


def _run(tmp_path, novelties, **budget):
    return run_curriculum(from_novelties(POGOSTICK, novelties),
                          RunConfig(method="rapid_her_tl", eval_episodes=100, budget=budget), tmp_path)


def _fells_and_crafts(kb, provenance: str, novelty: str, gain: str):
    """The operator learned in a novelty that yields ``gain``, scored against its truth."""
    truth = load_novelty(novelty).ground_truth.learned_operator
    [op] = [op for op in kb.operators.values() if str(op.provenance).split("@")[0] == provenance and op.enabled
            and f"(increase (inventory {gain}) 1)" in map(str, op.effects)]
    return score(op, truth)


def test_axe_dynamite_fire_with_rapid_her_tl(tmp_path, planner):
    """The issue's target: every stage at 0.99 over 100 evaluation episodes; the KB after
    fire, loaded by a fresh agent, plans and succeeds with no learning."""
    results = _run(tmp_path, ["axe_to_break", "dynamite", "fire"], total_steps=400_000)
    assert [r.eval_success >= 0.99 for r in results] == [True] * len(results), \
        [(r.stage, r.learning_steps, r.eval_success) for r in results]
    kb = read_dir(tmp_path / "knowledge" / "03_fire")
    assert _fells_and_crafts(kb, "observed:axe_to_break", "axe_to_break", "tree_log")[1] == 1.0
    assert _fells_and_crafts(kb, "observed:dynamite", "dynamite", "pogo_stick")[1] == 1.0
    assert any(op.provenance.origin == "observed" and op.meta.action == "extinguish"
               for op in kb.operators.values())
    fresh = Agent.from_domain(tmp_path / "knowledge" / "03_fire", planner=planner)
    env = make_env(POGOSTICK, ["axe_to_break", "dynamite", "fire"])
    assert sum(fresh.run_episode(env, seed=700 + k, learn=False).success for k in range(10)) >= 9


def test_axe_dynamite_the_papers_way(tmp_path):
    """Action models off: RL executors alone, written back SAM-style."""
    results = _run(tmp_path, ["axe_to_break", "dynamite"], total_steps=400_000, action_models=False)
    assert [r.eval_success >= 0.99 for r in results] == [True] * len(results), \
        [(r.stage, r.learning_steps, r.eval_success) for r in results]
    kb = read_dir(tmp_path / "knowledge" / "02_dynamite")
    for novelty in ("axe_to_break", "dynamite"):
        truth = load_novelty(novelty).ground_truth.learned_operator
        learned = [op for op in kb.operators.values() if (op.provenance.origin, op.provenance.novelty) == ("learned", novelty)]
        assert learned and score(learned[0], truth)[1] == 1.0
