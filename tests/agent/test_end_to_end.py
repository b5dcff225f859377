"""A real end-to-end learning run (small budget, one novelty) in the default suite.

The agent meets `axe_to_break`, fails at `break`, learns an executor with HER + transfer,
writes the operator back, and finishes the task; a fresh agent that loads the written-back
domain then succeeds with no learning at all. The learned operator is scored against the
novelty's ground truth (which the agent never reads).
"""

from __future__ import annotations

import pytest

from kb_agent.agent import Agent, LearningBudget
from kb_agent.pddl import write
from kb_agent.world import load_novelty, make_env
from tests.agent.scoring import score
from tests.conftest import POGOSTICK


@pytest.fixture(scope="module")
def learned(tmp_path_factory, planner):
    agent = Agent.from_domain(POGOSTICK, method="rapid_her_tl", planner=planner,
                              budget=LearningBudget(total_steps=40_000), seed=0)
    agent.run_episode(make_env(POGOSTICK), seed=0)  # the world before the novelty
    agent.label = "axe_to_break"
    env = make_env(POGOSTICK, ["axe_to_break"])
    result = agent.run_episode(env, seed=1)
    out = tmp_path_factory.mktemp("knowledge")
    agent.save_executors(out)
    write(agent.kb, out)
    (out / "agent.yaml").write_text((POGOSTICK / "agent.yaml").read_text())
    return agent, result, env, out


def test_agent_recovers_and_writes_the_operator_back(learned):
    agent, result, _, _ = learned
    assert result.success, result.events
    assert result.learned == ["learned_break_tree_log_1"]
    record = agent.records[-1]
    assert record.reached and record.steps <= 40_000 and record.evaluation >= 0.9
    op = agent.kb.operators["learned_break_tree_log_1"]
    assert op.provenance == "learned:axe_to_break" and dict(op.meta)["supersedes"] == "break"
    assert not agent.kb.operators["break"].enabled  # kept, but no longer chosen


def test_learned_operator_matches_the_ground_truth(learned):
    agent, _, _, _ = learned
    truth = load_novelty("axe_to_break").ground_truth.learned_operator
    op = agent.kb.operators["learned_break_tree_log_1"]
    precision, recall, missing = score(op, truth)
    assert (precision, recall, missing) == (1.0, 1.0, set()), [str(e) for e in op.effects]


def test_a_fresh_agent_plans_with_the_written_back_domain(learned, planner):
    _, _, env, out = learned
    fresh = Agent.from_domain(out, planner=planner, seed=5)
    successes = sum(fresh.run_episode(env, seed=900 + k, learn=False).success for k in range(10))
    assert successes >= 9
    assert fresh.records == []  # nothing was learned again
