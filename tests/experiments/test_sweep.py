"""Sweeps: every cell of the grid a run of its own, in parallel; complete runs skipped; a failed
run or a dead worker named and the others kept; bad input refused before anything runs; the
Ray backend giving the local backend's metrics; statistics over seeds, seeded, hiding no run.

The runs are tiny (double_logs breaks nothing, so no learning), two seeds on two workers.
"""

from __future__ import annotations

import json
import os
import re
import shutil

import numpy as np
import pytest

from kb_agent.cli import main
from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, StageResult
from kb_agent.experiments.stats import bootstrap_ci, collect, estimate, success_auc, table
from kb_agent.experiments.sweep import RunOutcome, grid, run_sweep
from tests.conftest import ROOT

TINY = "domain: pogostick\nstages:\n  - episodes: 1\n  - novelty: double_logs\n    episodes: 1\n"
SETTINGS = ["--methods", "infogain", "--seeds", "2", "--eval-episodes", "2", "--budget", "2000"]


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    """The tiny sweep on the local backend: its curriculum file and its sweep directory."""
    root = tmp_path_factory.mktemp("sweep")
    curriculum = root / "tiny.yaml"
    curriculum.write_text(TINY)
    assert main(["sweep", str(curriculum), *SETTINGS, "--workers", "2", "--sweep-dir", str(root / "local")]) == 0
    return curriculum, root / "local"


def _metrics(run_dir) -> list[dict]:
    lines = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    return [{k: v for k, v in line.items() if k not in StageResult.MACHINE_DEPENDENT} for line in lines if "stage" in line]


def test_each_run_of_the_grid_has_its_own_directory(tiny_sweep):
    _, sweep_dir = tiny_sweep
    assert sorted(p.name for p in sweep_dir.iterdir()) == ["tiny-infogain-s0", "tiny-infogain-s1"]
    for seed in (0, 1):
        assert [(m["stage"], m["seed"], m["recovered"]) for m in _metrics(sweep_dir / f"tiny-infogain-s{seed}")] \
            == [("initial", seed, True), ("double_logs", seed, True)]


def test_a_second_sweep_skips_the_complete_runs(tiny_sweep, capsys):
    curriculum, sweep_dir = tiny_sweep
    before = {p: p.stat().st_mtime_ns for p in sweep_dir.glob("*/metrics.jsonl")}
    capsys.readouterr()
    assert main(["sweep", str(curriculum), *SETTINGS, "--sweep-dir", str(sweep_dir)]) == 0
    assert "0 done, 2 complete before, 0 failed" in capsys.readouterr().out
    assert {p: p.stat().st_mtime_ns for p in sweep_dir.glob("*/metrics.jsonl")} == before


def _initial_runs(sweep_dir):
    config = lambda method, seed: RunConfig(method=method, seed=seed, eval_episodes=1)  # noqa: E731
    return grid("initial", from_novelties("pogostick", []), ["infogain"], range(2), sweep_dir, config)


def _dies_on_seed_1(run) -> RunOutcome:
    if run.config.seed == 1:
        os._exit(9)  # as a kill -9 or the OOM killer would end it
    return RunOutcome(run.name, "done")


@pytest.mark.slow  # Ray's own start is most of its 30 s; an optional backend (`make test-slow` runs it)
def test_ray_gives_the_metrics_of_local_processes(tiny_sweep, tmp_path):
    ray = pytest.importorskip("ray")
    curriculum, local = tiny_sweep
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert main(["sweep", str(curriculum), *SETTINGS, "--backend", "ray", "--sweep-dir", str(tmp_path)]) == 0
    finally:
        ray.shutdown()
    for seed in (0, 1):
        assert _metrics(tmp_path / f"tiny-infogain-s{seed}") == _metrics(local / f"tiny-infogain-s{seed}")


def test_a_run_that_fails_is_named_and_the_others_kept(tmp_path):
    runs = _initial_runs(tmp_path)
    runs[1].run_dir.mkdir(parents=True)
    (runs[1].run_dir / "plan_cache").write_text("a file where the run keeps its plans: it cannot")
    outcomes = run_sweep(runs, workers=2)
    assert [(o.name, o.status) for o in outcomes] == [("initial-infogain-s0", "done"),
                                                      ("initial-infogain-s1", "failed")]
    assert "plan_cache" in outcomes[1].error and "\n" not in outcomes[1].error
    assert (runs[0].run_dir / "metrics.jsonl").is_file()


def test_a_worker_that_dies_is_named_and_the_others_kept(tmp_path):
    outcomes = run_sweep(_initial_runs(tmp_path), workers=2, task=_dies_on_seed_1)
    assert [(o.name, o.status) for o in outcomes] == [("initial-infogain-s0", "done"),
                                                      ("initial-infogain-s1", "failed")]
    assert "worker process died" in outcomes[1].error


BAD = [
    (["--methods", "infogain,magic"], "--methods: unknown method magic"),
    (["--workers", "0"], "--workers: must be >= 1"),
    (["--seeds", "0"], "--seeds: must be >= 1"),
    (["--backend", "ray", "--address", "127.0.0.1:1"], "Ray address 127.0.0.1:1 does not answer"),
    (["--address", "127.0.0.1:1"], "--address names a Ray cluster"),
]
BAD_FILES = [
    (TINY.replace("double_logs", "no_such_novelty"), "[stages.1.novelty]: no such novelty"),
    (TINY + "sweep:\n  methods: [infogain]\n  budget: {total_steps: -5}\n", "total_steps must be an integer >= 1"),
    (TINY + "sweep:\n  methods: [infogain]\n  budget: {success_threshold: 1.5}\n",
     "success_threshold must be in [0, 1]"),
    (TINY + "sweep:\n  methods: [magic]\n", "[sweep.methods]: Value error, unknown method 'magic'"),
]


@pytest.mark.parametrize("options, wanted", BAD + [([], wanted) for _, wanted in BAD_FILES])
def test_bad_input_is_refused_in_one_line_before_anything_runs(tmp_path, capsys, options, wanted):
    text = next((t for t, w in BAD_FILES if w == wanted), TINY)
    (tmp_path / "tiny.yaml").write_text(text)
    try:
        code = main(["sweep", str(tmp_path / "tiny.yaml"), *options, "--sweep-dir", str(tmp_path / "sweep")])
    except SystemExit as exit_:  # refused by argparse, which exits
        code = exit_.code
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and wanted in err, err
    assert not (tmp_path / "sweep").exists()


def test_a_run_directory_of_another_configuration_is_refused(tiny_sweep, capsys):
    curriculum, sweep_dir = tiny_sweep
    code = main(["sweep", str(curriculum), *SETTINGS, "--eval-episodes", "3", "--sweep-dir", str(sweep_dir)])
    assert code == 2 and "holds a run with another configuration" in capsys.readouterr().err


def test_a_dry_run_prints_the_grid_and_its_cost_and_runs_nothing(tmp_path, capsys):
    paper = ROOT / "examples" / "curricula" / "paper.yaml"
    assert main(["sweep", str(paper), "--dry-run", "--sweep-dir", str(tmp_path / "paper")]) == 0
    out = capsys.readouterr().out
    assert "sweep of 50 runs" in out and "5 methods x 10 seeds" in out
    assert "64,000,000 env steps" in out  # 5 methods x 10 seeds x 3 novelties (her: 4 stages) x 400k
    assert "24.0x the training" in out  # 300 episodes of 40 steps every 500 steps
    assert not (tmp_path / "paper").exists()


def test_a_grid_too_big_to_hold_is_refused_before_it_is_built(tmp_path, capsys):
    paper = ROOT / "examples" / "curricula" / "paper.yaml"
    code = main(["sweep", str(paper), "--dry-run", "--seeds", "100000000", "--sweep-dir", str(tmp_path / "s")])
    err = capsys.readouterr().err
    assert code == 2 and "at most 100,000 runs in one sweep" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "s").exists()


def test_the_bootstrap_is_seeded_and_its_interval_holds_the_median():
    data = [120, 80, 95, 300, 110, 90, 105, 2_000, 100, 85]
    low, high = bootstrap_ci(data, np.median, seed=3)
    assert low <= np.median(data) <= high < 2_000
    assert bootstrap_ci(data, np.median, seed=3) == (low, high) != bootstrap_ci(data, np.mean, seed=3)
    found = estimate(data, seed=3)
    assert found.median_ci == (low, high) and found.mean_ci[0] <= found.mean <= found.mean_ci[1]
    assert estimate([7.0]).median_ci == (7.0, 7.0) and estimate([]) is None


def test_the_success_auc_counts_learning_then_the_evaluation_up_to_the_horizon():
    fields = dict(index=1, stage="s", novelties=["s"], method="m", seed=0, learning_steps=0, learning_episodes=0,
                  recovered=True, learned=[], eval_episodes=10, wall_time=0.0, operators=1, diff="")
    # two attempts of RL, the second from step 200: a window's rate holds from where it was measured
    learned = StageResult(**fields, eval_success=1.0, curves=[[(100, 0.0), (200, 0.5)], [(100, 1.0)]],
                          env_steps=300)
    # 0.5 over steps 200-300 (first attempt's last window), then 1.0: the evaluation from 300
    assert success_auc(learned, 400) == pytest.approx((0.5 * 100 + 1.0 * 100) / 400)
    closed = StageResult(**fields, eval_success=1.0, curves=[], env_steps=100)  # experiments: no curve
    assert success_auc(closed, 400) == pytest.approx(0.75) and success_auc(closed, 100) == pytest.approx(0.0)
    failed = StageResult(**fields | {"recovered": False}, eval_success=0.2, curves=[], env_steps=400)
    assert success_auc(failed, 400) == 0.0


def test_bench_curriculum_prints_the_statistics(tiny_sweep, capsys):
    assert main(["bench", "curriculum", str(tiny_sweep[1])]) == 0
    out = capsys.readouterr().out
    assert "pogostick: initial -> double_logs" in out and "stage 1: double_logs" in out
    assert "  2/2  of seeds 0, 1" in out
    assert re.search(r"env steps to recover +2  [\d.,]+ \[[\d.,]+, [\d.,]+\] +[\d.,]+ \[[\d.,]+, [\d.,]+\]\n", out)
    assert re.search(r"success AUC \([\d,]+\) +2  [\d.]+ \[", out)
    # forgetting: the final KB back in the world before the novelty, measured once per run
    initial, last = out.split("stage 1: double_logs")
    assert re.search(r"after the curriculum +2  [01]\.\d\d \[", initial) and "after the curriculum" not in last
    forgetting = json.loads((tiny_sweep[1] / "tiny-infogain-s0" / "forgetting.json").read_text())
    assert list(forgetting) == ["00_initial"] and 0.0 <= forgetting["00_initial"] <= 1.0


def test_runs_that_did_not_recover_or_stopped_are_shown_not_dropped(tiny_sweep, tmp_path):
    for seed in (0, 1, 2):
        shutil.copytree(tiny_sweep[1] / "tiny-infogain-s1", tmp_path / f"s{seed}")
        config = json.loads((tmp_path / f"s{seed}" / "config.json").read_text())
        config["config"]["seed"] = seed
        (tmp_path / f"s{seed}" / "config.json").write_text(json.dumps(config))
    lines = (tmp_path / "s1" / "metrics.jsonl").read_text().splitlines()
    failed = json.loads(lines[1]) | {"recovered": False, "eval_success": 0.5, "seed": 1}
    (tmp_path / "s1" / "metrics.jsonl").write_text(lines[0] + "\n" + json.dumps(failed) + "\n")
    (tmp_path / "s2" / "metrics.jsonl").write_text(lines[0] + "\n")  # stopped after the first stage
    text = table(collect([tmp_path]), resamples=200)
    stage = text.split("stage 1: double_logs")[1]
    assert "  1/3  of seeds 0, 1, 2" in stage and "env steps to recover *      1" in stage
    assert f"* not recovered: seed 1: {failed['env_steps']} env steps, eval 0.50" in stage
    assert "* no record (failed or not run yet): seeds 2" in stage
    assert "final evaluation            2  0.75" in stage  # over both runs that reached the stage
