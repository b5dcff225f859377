"""The same seed and config give the same run, on a busy machine too.

One learning stage (axe_to_break, the default method: diagnosis, action models, the
planner) is run twice in fresh run directories: once on a quiet machine, once with both
cores kept busy by other processes and every search at the planner's first limit answered
as a timeout (so each call goes down the ladder: the other searches, then the first search
with twice the time). Metrics (wall and planner times aside) and the knowledge written must
be identical: nothing the agent learns may depend on wall time (nor on which planner worker
process answered: UP used to write a domain's constants in a per-process order, and
ENHSP's plans followed it; see ``up_bridge._constants_in_order``). The timeouts are given,
not waited for: a real one kills the worker and its JVM, whose start then costs seconds per
search, and ``tests/planning/test_planner_faults.py`` checks those on the wall clock.
"""

from __future__ import annotations

import json
import subprocess
import sys

from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, StageResult, load_results, run_curriculum
from kb_agent.planning import PlanStatus, backends

CURRICULUM = from_novelties("pogostick", ["axe_to_break"])
CONFIG = RunConfig(eval_episodes=5, budget={"total_steps": 20_000})


def _metrics(run_dir) -> list[dict]:
    lines = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    return [{k: v for k, v in line.items() if k not in StageResult.MACHINE_DEPENDENT} for line in lines]


def _knowledge(run_dir) -> dict[str, str]:
    return {str(p.relative_to(run_dir)): p.read_text() for p in sorted((run_dir / "knowledge").rglob("*"))
            if p.suffix in (".pddl", ".txt", ".json")}


class FirstLimitTimesOut:
    """A backend whose every search at the run's first planner limit is a timeout."""

    def __init__(self, inner):
        self.inner, self.name, self.given = inner, inner.name, 0

    def prepare(self):
        pass

    def solve(self, domain, problem, engine, timeout, search=""):
        if timeout <= CONFIG.planner_timeout:
            self.given += 1
            return PlanStatus.TIMEOUT, [], ""
        return self.inner.solve(domain, problem, engine, timeout, search)


def test_a_busy_machine_and_timed_out_planner_calls_change_nothing(tmp_path, monkeypatch):
    run_curriculum(CURRICULUM, CONFIG, tmp_path / "quiet")
    tight = FirstLimitTimesOut(backends.backend_for("enhsp"))
    monkeypatch.setitem(backends.BACKENDS, tight.name, tight)
    # each loop ends with this process, should the test run be killed before its finally
    spin = "import os\nparent = os.getppid()\nwhile os.getppid() == parent: pass"
    busy = [subprocess.Popen([sys.executable, "-c", spin]) for _ in range(2)]
    try:
        run_curriculum(CURRICULUM, CONFIG, tmp_path / "busy")
    finally:
        for process in busy:
            process.kill()
    timeouts = [r.planner_timeouts for r in load_results(tmp_path / "busy")]
    assert tight.given > 0 and sum(timeouts) > 0  # the calls timed out and were made again
    assert _metrics(tmp_path / "busy") == _metrics(tmp_path / "quiet")
    assert _knowledge(tmp_path / "busy") == _knowledge(tmp_path / "quiet")
