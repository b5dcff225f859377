"""Faults during a run are logged events or clear errors, never crashes."""

from __future__ import annotations

import shutil

import pytest

from kb_agent.agent import Agent
from kb_agent.errors import KBAgentError
from kb_agent.planning import Planner, PlanStatus
from kb_agent.world import make_env
from tests.conftest import POGOSTICK


class TimesOut:
    """A planner backend whose every search times out (real timeouts: tests/planning)."""

    name = "times-out"

    def prepare(self):
        pass

    def solve(self, domain, problem, engine, timeout, search=""):
        return PlanStatus.TIMEOUT, [], f"no plan within the {timeout:g} s timeout"


def test_planner_timeout_is_a_logged_event(tmp_path):
    agent = Agent.from_domain(POGOSTICK, planner=Planner(timeout=0.01, backend=TimesOut()))
    result = agent.run_episode(make_env(POGOSTICK), seed=0, learn=False)
    assert not result.success
    assert any(e.startswith("planning timeout") for e in result.events)


def test_planner_unavailable_is_a_logged_event_and_no_gap_to_learn(monkeypatch):
    """Java missing is said once per plan asked, and the episode ends: no experiment or RL
    is spent on it, as on a KB with no plan (it had run 200 experiments, none could plan)."""
    monkeypatch.setenv("PATH", "/nonexistent")
    agent = Agent.from_domain(POGOSTICK, planner=Planner())
    result = agent.run_episode(make_env(POGOSTICK), seed=0)
    assert any("java not found" in e for e in result.events)
    assert not result.success and result.steps == 0 and not agent.records and not agent.experiments


def test_a_corrupt_checkpoint_is_refused_clearly(tmp_path):
    from kb_agent.kb import Operator, OperatorMeta
    from kb_agent.pddl import read_dir, write

    kb = read_dir(POGOSTICK)
    kb.add_operator(Operator("learned_x", provenance="learned:t",
                             meta=OperatorMeta(executor="executors/learned_x.pt", supersedes="break")))
    write(kb, tmp_path)
    shutil.copy(POGOSTICK / "agent.yaml", tmp_path)
    (tmp_path / "executors").mkdir()
    (tmp_path / "executors" / "learned_x.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(KBAgentError, match="learned_x.pt"):
        Agent.from_domain(tmp_path)


def test_bad_agent_yaml_names_file_and_field(tmp_path):
    for name in ("domain.pddl", "problem.pddl"):
        shutil.copy(POGOSTICK / name, tmp_path)
    (tmp_path / "agent.yaml").write_text("placeholders: {entities: -1}\nexecutors: {}\n")
    with pytest.raises(KBAgentError, match=r"agent.yaml \[placeholders.entities\]"):
        Agent.from_domain(tmp_path)
