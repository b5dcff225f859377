"""Recovery by experiments (the infogain method) and the diagnosis of an impasse with no plan."""

from __future__ import annotations

from kb_agent.agent import Agent, LearningBudget
from kb_agent.agent.reachability import unreachable
from kb_agent.pddl import read_dir
from kb_agent.world import make_env


def test_axe_is_recovered_by_experiments_with_no_rl(planner):
    """From a real env run: the failed break, three experiments (break facing the new axe,
    break facing a tree, break facing a tree holding the axe), a plan, the goal."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner,
                              budget=LearningBudget(total_steps=2_000))
    agent.enter_novelty("axe_to_break")
    result = agent.run_episode(make_env("pogostick", ["axe_to_break"]), seed=5)
    [record] = agent.records
    assert result.success and record.closed_by == "experiments" and record.steps == 0  # no RL step
    assert 1 <= record.experiments <= 10 and result.steps < 100
    fells = [agent.kb.operators[n] for n in result.learned if "tree_log" in str(agent.kb.operators[n].effects)]
    assert fells and all("(holding axe)" in str(op.precondition) for op in fells)
    assert not agent.kb.operators["break"].enabled
    again = agent.run_episode(make_env("pogostick", ["axe_to_break"]), seed=6, learn=False)
    assert again.success  # the KB now plans the task from a fresh map


def test_no_plan_is_diagnosed_with_what_nothing_produces(pogostick_kb):
    kb = pogostick_kb
    kb.disable_operator("craft_plank", "test")  # planks now have no source
    missing, roots = unreachable(kb, kb.task.init)
    assert missing == ["(inventory pogo_stick) up"]
    assert "(inventory plank) up" in roots


def test_a_reachable_goal_has_nothing_missing():
    kb = read_dir("pogostick")
    assert unreachable(kb, kb.task.init) == ([], [])
