"""`kb-agent bench TARGET --json`: one JSON document on stdout, the progress on stderr, with
the settings and the numbers the text shows. The numbers are measured, not asserted: each test
checks that the document holds what was measured, the same the text prints.

One real run of axe_to_break (experiments close it, no RL) is the run directory the targets
that read runs (agent, curriculum, score, refused) are given.
"""

from __future__ import annotations

import json
import shutil

import pytest

from kb_agent.agent import QuietReporter
from kb_agent.cli import main
from kb_agent.commands.bench import her as bench_her
from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, load_results, run_curriculum
from kb_agent.experiments.scoring import score_run
from tests.conftest import POGOSTICK

AGENT = ["bench", "agent", "--novelty", "axe_to_break", "--method", "infogain", "--seeds", "1",
         "--eval-episodes", "2", "--budget", "2000"]


def _parsed(out: str) -> dict:
    """The whole of stdout as one JSON document; NaN or Infinity in it fails the test."""
    def refuse(name):
        raise AssertionError(f"{name} in the JSON")

    return json.loads(out, parse_constant=refuse)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A real run of axe_to_break (closed by experiments, no RL), its extras off."""
    path = tmp_path_factory.mktemp("bench") / "run"
    run_curriculum(from_novelties(POGOSTICK, ["axe_to_break"], with_initial=False),
                   RunConfig(eval_episodes=2, extras=False), path, reporter=QuietReporter())
    return path


def test_agent(run_dir, tmp_path, monkeypatch, capsys):
    """The run itself is the module's run copied, not run again: the smallest real `bench agent`
    (this curriculum, 2 evaluation episodes) took 17 s here (the initial stage, the jump-start,
    GIF and forgetting probes it keeps on, the planner's start), over this file's budget. What
    the command prints of the runs it was given is real: the report is written, read back."""
    def run_curriculum(curriculum, config, path, **kwargs):
        shutil.copytree(run_dir, path)
        return load_results(path)

    monkeypatch.setattr("kb_agent.experiments.runner.run_curriculum", run_curriculum)
    out = tmp_path / "agent"
    assert main([*AGENT, "--out", str(out), "--json"]) == 0
    found = _parsed(capsys.readouterr().out)
    assert set(found) == {"settings", "runs", "summary", "report"}
    assert found["settings"]["budget"]["total_steps"] == 2000 and found["settings"]["novelties"] == ["axe_to_break"]
    (run,) = found["runs"]
    (result,) = load_results(out / "infogain-s0")
    assert (run["method"], run["seed"]) == ("infogain", 0)
    assert run["stages"] == [{"stage": "axe_to_break", "env_steps": result.env_steps, "recovered": result.recovered,
                              "eval_success": result.eval_success}]
    (summary,) = found["summary"]
    steps = result.env_steps
    assert (summary["novelty"], summary["env_steps_median"], summary["runs"]) == ("axe_to_break", steps, 1)
    shutil.rmtree(out)
    assert main([*AGENT, "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"{steps:,} [{steps:,}-{steps:,}], {summary['recovered']}/1" in text and f"report: {found['report']}" in text


def test_curriculum(run_dir, capsys):
    options = ["bench", "curriculum", str(run_dir), "--resamples", "100"]
    assert main([*options, "--json"]) == 0
    found = _parsed(capsys.readouterr().out)
    assert set(found) == {"settings", "stages"} and found["settings"]["resamples"] == 100
    (stage,) = found["stages"]
    (method,) = stage["methods"]
    (last,) = load_results(run_dir)
    recover = method["metrics"]["env_steps_to_recover"]
    assert (method["method"], method["seeds"], method["recovered"]) == ("infogain", [0], int(last.recovered))
    assert method["metrics"]["final_evaluation"]["median"] == last.eval_success
    assert main(options) == 0
    text = capsys.readouterr().out
    if last.recovered:
        assert recover["median"] == last.env_steps
        assert f"{last.env_steps:,} [{last.env_steps:,}, {last.env_steps:,}]" in text
    else:
        assert recover is None and method["not_recovered"][0]["env_steps"] == last.env_steps
    horizon = stage["success_auc_horizon"]
    assert f"success AUC ({horizon:,})" in text


def test_score(run_dir, capsys):
    assert main(["bench", "score", str(run_dir), "--json"]) == 0
    found = _parsed(capsys.readouterr().out)
    (run,) = found["runs"]
    (stage,) = run["stages"]
    (score,) = score_run(run_dir)
    assert run["run_dir"] == str(run_dir) and stage["stage"] == score.stage == "axe_to_break"
    assert stage["rules"] == list(score.rules) and stage["matched"] == {k: list(v) for k, v in score.matched.items()}
    hits, total = stage["pre_recall"]
    assert (hits, total) == (score.pre_recall.hits, score.pre_recall.total)
    assert main(["bench", "score", str(run_dir)]) == 0
    assert f"{hits / total:.2f} ({hits}/{total})" in capsys.readouterr().out


def test_refused(run_dir, capsys):
    options = ["bench", "refused", str(run_dir), "--action", "break", "--maps", "2"]
    assert main([*options, "--json"]) == 0
    found = _parsed(capsys.readouterr().out)
    assert found["settings"] == {"action": "break", "maps": 2, "stage": None}
    (row,) = found["runs"]
    assert (row["stage"], row["maps"], len(row["map_seeds"])) == ("axe_to_break", 2, 2)
    assert row["eval_success"] == load_results(run_dir)[-1].eval_success and 0 <= row["won"] <= 2
    assert main(options) == 0
    assert f"{row['won']}/2 ({row['won_share']:.2f})" in capsys.readouterr().out


def _recording(monkeypatch, module, names: list[str]) -> dict:
    """Each of ``module``'s functions ``names`` still measuring, what it returned kept by name."""
    returned = {}
    for name in names:
        def kept(*args, real=getattr(module, name), name=name, **kwargs):
            returned[name] = real(*args, **kwargs)
            return returned[name]
        monkeypatch.setattr(module, name, kept)
    return returned


def test_env(monkeypatch, capsys):
    import kb_agent.world.bench as world_bench

    returned = _recording(monkeypatch, world_bench, ["single_env_rate", "vector_env_rate", "reset_time_ms"])
    options = ["bench", "env", "--steps", "200", "--envs", "2", "--resets", "5"]
    assert main([*options, "--json"]) == 0
    found = _parsed(capsys.readouterr().out)
    assert found["settings"] == {"domain": "pogostick", "novelties": [], "steps": 200, "envs": 2, "resets": 5,
                                 "seed": 0}
    assert (found["single_env_steps_per_s"], found["vector_env_steps_per_s"], found["reset_ms"]) == (
        returned["single_env_rate"], returned["vector_env_rate"], returned["reset_time_ms"])
    assert main(options) == 0
    assert f"{returned['reset_time_ms']:>10.3f} ms (mean of 5)" in capsys.readouterr().out


def test_her(monkeypatch, capsys):
    from dataclasses import asdict

    returned = []
    real = bench_her.run_one
    monkeypatch.setattr(bench_her, "run_one", lambda *args: returned.append(real(*args)) or returned[-1])
    assert main(["bench", "her", "--bits", "1", "--steps", "50", "--eval-episodes", "1", "--jobs", "1",
                 "--json"]) == 0
    captured = capsys.readouterr()
    found = _parsed(captured.out)
    assert set(found) == {"settings", "rows", "wall_time"} and found["settings"]["bits"] == [1]
    assert found["rows"] == [asdict(r) for r in sorted(returned, key=lambda r: r.learner)]
    for row in found["rows"]:  # the progress lines, on stderr, say the same
        assert row["budget"] == 50 and (f"done: {row['learner']} n=1: greedy {row['greedy_success']:.2f} after "
                                        f"{row['steps']} steps") in captured.err


def test_nan_and_infinity_are_written_as_null(capsys):
    from kb_agent.commands.bench._json import print_json

    print_json({"rate": float("inf"), "rows": [{"mean": float("nan"), "n": 3}], "ci": (float("-inf"), 0.5)})
    assert _parsed(capsys.readouterr().out) == {"rate": None, "rows": [{"mean": None, "n": 3}], "ci": [None, 0.5]}
