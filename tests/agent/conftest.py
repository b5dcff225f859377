"""Agent fixtures: one shared planner (its cache spares a JVM per identical problem)."""

from __future__ import annotations

import pytest

from kb_agent.planning import PlanCache, Planner


@pytest.fixture(scope="session")
def planner(tmp_path_factory):
    return Planner(timeout=30, cache=PlanCache(tmp_path_factory.mktemp("plans")))
