"""The same seed and config give the same run, on a busy machine too.

One learning stage (axe_to_break, the default method: diagnosis, action models, the
planner) is run twice in fresh run directories: once on a quiet machine with a generous
planner limit, once with both cores kept busy by other processes and the planner's first
limit far below a cold solve's time (so its calls time out and are made again with more
time). Metrics (wall and planner times aside) and the knowledge written must be identical:
nothing the agent learns may depend on wall time (nor on which planner worker process
answered: UP used to write a domain's constants in a per-process order, and ENHSP's plans
followed it; see ``up_bridge._constants_in_order``).
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace


from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, StageResult, run_curriculum

CURRICULUM = from_novelties("pogostick", ["axe_to_break"])
CONFIG = RunConfig(eval_episodes=5, budget={"total_steps": 20_000})


def _metrics(run_dir) -> list[dict]:
    lines = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    return [{k: v for k, v in line.items() if k not in StageResult.MACHINE_DEPENDENT} for line in lines]


def _knowledge(run_dir) -> dict[str, str]:
    return {str(p.relative_to(run_dir)): p.read_text() for p in sorted((run_dir / "knowledge").rglob("*"))
            if p.suffix in (".pddl", ".txt", ".json")}


def test_a_busy_machine_and_a_tight_planner_limit_change_nothing(tmp_path):
    run_curriculum(CURRICULUM, CONFIG, tmp_path / "quiet")
    # each loop ends with this process, should the test run be killed before its finally
    spin = "import os\nparent = os.getppid()\nwhile os.getppid() == parent: pass"
    busy = [subprocess.Popen([sys.executable, "-c", spin]) for _ in range(2)]
    try:
        run_curriculum(CURRICULUM, replace(CONFIG, planner_timeout=0.2), tmp_path / "busy")
    finally:
        for process in busy:
            process.kill()
    timeouts = [json.loads(x)["planner_timeouts"] for x in (tmp_path / "busy" / "metrics.jsonl").open()]
    assert sum(timeouts) > 0  # the tight limit was met, and calls were made again
    assert _metrics(tmp_path / "busy") == _metrics(tmp_path / "quiet")
    assert _knowledge(tmp_path / "busy") == _knowledge(tmp_path / "quiet")
