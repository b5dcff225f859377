"""The agent's split into rooms changed no behaviour: runs recorded before it are repeated.

``tests/fixtures/before_rooms/`` holds what four runs wrote at commit a2cbc31, before the
agent was split (axe_to_break -> dynamite, budget 20,000, 20 evaluation episodes, seeds 0
and 1; the default method, and ``rapid_dqn --no-action-models``): each stage's metrics line
and each knowledge folder's domain.pddl. The same runs now must give the same numbers and
the same knowledge. What changed on purpose is normalised: wall times, the fields added
since (planner counts, env steps) and ``recovered`` (now: the evaluation met the threshold)
are left out, the
stage diff no longer shows the scratch task state (``~ task``: planning no longer writes the
state it plans from into the KB), ``learned`` is a list of names (it held joined strings).
"""

from __future__ import annotations

import json

import pytest

from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, run_curriculum
from kb_agent.pddl import Source, parse_domain
from tests.conftest import FIXTURES_DIR, POGOSTICK

BEFORE = FIXTURES_DIR / "before_rooms"
RUNS = {"default-s0": ("rapid_her_tl", 0, True), "default-s1": ("rapid_her_tl", 1, True),
        "dqn-s0": ("rapid_dqn", 0, False), "dqn-s1": ("rapid_dqn", 1, False)}


def _comparable(line: dict) -> dict:
    dropped = ("wall_time", "recovered", "env_steps", "eval_steps", "experiments")  # added or redefined since
    line = {k: v for k, v in line.items() if k not in dropped and not k.startswith("planner_")}
    line["diff"] = "\n".join(x for x in line["diff"].splitlines() if x != "~ task (initial state or goal)")
    line["learned"] = sorted(name for item in line["learned"] for name in item.split(", "))
    line["curves"] = [[list(point) for point in curve] for curve in line["curves"]]
    return line


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(RUNS))
def test_runs_recorded_before_the_split_are_repeated(tmp_path, name):
    method, seed, action_models = RUNS[name]
    config = RunConfig(method=method, seed=seed, eval_episodes=20,
                       budget={"total_steps": 20_000, "episode_steps": 40, "action_models": action_models})
    run_curriculum(from_novelties(POGOSTICK, ["axe_to_break", "dynamite"]), config, tmp_path)
    before = [json.loads(line) for line in (BEFORE / name / "metrics.jsonl").read_text().splitlines()]
    after = [r for line in (tmp_path / "metrics.jsonl").read_text().splitlines() if "stage" in (r := json.loads(line))]
    assert [_comparable(x) for x in after] == [_comparable(x) for x in before]
    for stage in sorted(p.name for p in (BEFORE / name).iterdir() if p.is_dir()):
        old = parse_domain(Source((BEFORE / name / stage / "domain.pddl").read_text(), "before"))
        new = parse_domain(Source((tmp_path / "knowledge" / stage / "domain.pddl").read_text(), "after"))
        assert new == old, f"{stage}: {old.diff(new)}"
