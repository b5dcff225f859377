"""The agent is not pogostick-shaped: the bakery domain plans and succeeds with no code change."""

from __future__ import annotations

from kb_agent.agent import Agent
from kb_agent.world import make_env
from tests.conftest import ROOT


def test_the_agent_bakes_bread(planner):
    bakery = ROOT / "domains" / "bakery"
    agent = Agent.from_domain(bakery, planner=planner)
    env = make_env(bakery)
    results = [agent.run_episode(env, seed=k, learn=False) for k in range(10)]
    assert all(r.success for r in results), [r.events for r in results]
    assert all(not r.failures for r in results)  # the PDDL is right about this world
