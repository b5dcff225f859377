"""`kb-agent bench suite`: every shipped novelty file in the suite once, with what it requires
and the world it names; the sums (n/N, median, p90, scores as counts; a failed run not
recovered, never dropped); unknown names refused with what exists; and one real run of the
command on one cheap novelty, whose tables show what its run directory measured."""

from __future__ import annotations

import argparse
import json

import pytest

from kb_agent.cli import main
from kb_agent.commands.bench import suite as bench
from kb_agent.experiments import suite
from kb_agent.experiments.rundir import StageResult
from kb_agent.experiments.runner import RunConfig, load_results, run_curriculum
from kb_agent.experiments.scoring import Ratio, StageScore, score_run
from kb_agent.experiments.sweep import RunOutcome, grid
from kb_agent.resources import shipped_domains
from kb_agent.world import load_novelty
from tests.conftest import ROOT

SHIPPED = [*(ROOT / "novelties").glob("*.yaml"), *(ROOT / "domains").glob("*/novelties/*.yaml")]


def test_every_shipped_novelty_file_is_in_the_suite_once_in_its_world_after_what_it_requires():
    entries = suite.shipped_suite()
    assert sorted(n.file.resolve() for n in entries) == sorted(p.resolve() for p in SHIPPED)
    for n in entries:
        novelty = load_novelty(n.file)
        assert (n.world, n.name, n.chain[-1]) == (novelty.world, n.file.stem, n.file.stem)
        for k, name in enumerate(n.chain):  # each requirement before what requires it, each once
            assert set(load_novelty(name, ROOT / "domains" / n.world).requires) <= set(n.chain[:k])
        assert len(set(n.chain)) == len(n.chain)
        assert [s.label for s in n.curriculum().stages] == ["initial", *n.chain]
        assert n.curriculum().domain_dir().resolve() == (ROOT / "domains" / n.world).resolve()
    assert next(n for n in entries if n.name == "fire").chain == ("dynamite", "fire")


def test_a_domain_folders_own_novelties_are_in_the_suite_and_a_name_twice_is_refused(tmp_path, monkeypatch):
    own = tmp_path / "pogostick" / "novelties"
    own.mkdir(parents=True)
    text = (ROOT / "novelties" / "heavy_pogo.yaml").read_text()
    (own / "heavier_pogo.yaml").write_text(text.replace("name: heavy_pogo", "name: heavier_pogo")
                                           .replace("rules:", "requires: [dynamite]\nrules:", 1))
    monkeypatch.setattr(suite, "DOMAINS", tmp_path)
    found = next(n for n in suite.shipped_suite() if n.name == "heavier_pogo")
    assert (found.world, found.chain, found.file) == ("pogostick", ("dynamite", "heavier_pogo"), own / "heavier_pogo.yaml")
    (own / "heavy_pogo.yaml").write_text(text)
    with pytest.raises(suite.KBAgentError, match="pogostick-heavy_pogo"):
        suite.shipped_suite()


@pytest.mark.parametrize("options,message", [
    (["--world", "atlantis"], f"no such world; shipped worlds: {', '.join(shipped_domains())}"),
    (["--novelty", "dragons"], "no such shipped novelty; shipped: "),
    (["--world", "trading", "--novelty", "fire"], "a novelty of pogostick, not of --world trading"),
])
def test_an_unknown_world_or_novelty_is_one_line_saying_what_exists(options, message, capsys, tmp_path):
    assert main(["bench", "suite", *options, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert "shipped: " not in message or "pogostick: axe_to_break" in err  # what exists, by world
    assert not any(tmp_path.iterdir())


# --- the sums ------------------------------------------------------------------------------


def _result(env_steps: int, recovered: bool = True, rl: int = 0, experiments: int = 1) -> StageResult:
    return StageResult(1, "x", ["x"], "infogain", 0, rl, 0, recovered, [], 1.0 if recovered else 0.5, 5, 1.0, [], 5,
                       "", env_steps, experiments=experiments, planner_calls=env_steps // 10)


def _score(hits: int, total: int) -> StageScore:
    return StageScore("x", (), {}, Ratio(hits, total), Ratio(hits, total), Ratio(total, total), Ratio(0, total), (), ())


def _row(world: str, result: StageResult | None, score: StageScore | None = None) -> suite.SuiteRow:
    return suite.SuiteRow(world, "x", 0, "failed" if result is None else "done", "" if result else "boom",
                          result, score)


ROWS = [_row("a", _result(10), _score(1, 2)), _row("a", _result(40, rl=30, experiments=3), _score(2, 2)),
        _row("a", _result(100, recovered=False)), _row("a", None), _row("b", _result(20), _score(0, 1))]


def test_nearest_rank_percentile():
    assert suite.nearest_rank(list(range(1, 11)), 0.9) == 9
    assert suite.nearest_rank(list(range(20, 0, -1)), 0.9) == 18
    assert suite.nearest_rank([7], 0.9) == 7 and suite.nearest_rank([3, 1], 0.9) == 3


def test_a_world_and_all_summed_a_failed_run_counted_not_recovered():
    a, b, everything = suite.by_world(ROWS)
    assert [s.label for s in (a, b, everything)] == ["a", "b", suite.ALL]
    assert (a.runs, a.failed, a.recovered, a.zero_rl) == (4, 1, 2, 1)
    assert (a.median("env_steps"), a.p90("env_steps"), sum(a.values("experiments"))) == (40, 100, 5)
    assert (everything.runs, everything.recovered, everything.zero_rl) == (5, 3, 2)
    assert (everything.median("env_steps"), everything.p90("env_steps")) == (30, 100)
    assert everything.ratio("pre_precision") == Ratio(3, 5) and everything.ratio("eff_recall") == Ratio(0, 5)
    sheet = bench.world_sheet([a, b, everything], _args())
    assert sheet.rows[0][:8] == ("a", "4", "1", "2/4", "1/4", "40", "100", "1")
    assert sheet.rows[2][:7] == (suite.ALL, "5", "1", "3/5", "2/5", "30", "100")
    assert sheet.rows[2][10:] == ("0.60 (3/5)", "0.60 (3/5)", "1.00 (5/5)", "0.00 (0/5)")
    (only,) = suite.by_novelty(ROWS[:4])
    assert bench.novelty_sheet([only]).rows[0] == ("a/x", "2/4", "1/4", "1", "40 [10-100]", "0 [0-30]",
                                                     "1.00 [0.50-1.00]")


def test_a_failed_run_is_a_row_not_recovered(tmp_path):
    (entry,) = suite.select(suite.shipped_suite(), names=["heavy_pogo"])
    (run,) = grid(entry.label, entry.curriculum(), ["infogain"], [0], tmp_path,
                  lambda method, seed: RunConfig(method=method, seed=seed))
    row = suite.read_row(entry, run, RunOutcome(run.name, "failed", error="KeyError: 'door'"))
    assert (row.status, row.recovered, row.zero_rl, row.result, row.error) == ("failed", False, False, None,
                                                                               "KeyError: 'door'")
    assert bench._progress(row) == "pogostick/heavy_pogo seed 0: FAILED: KeyError: 'door'"


def _args(*options: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    return parser.parse_args(list(options))


# --- one real run --------------------------------------------------------------------------


def test_one_real_run_of_the_command_prints_what_its_run_measured(tmp_path, capsys):
    out, md = tmp_path / "suite", tmp_path / "suite.md"
    options = ["bench", "suite", "--novelty", "heavy_pogo", "--seeds", "1", "--eval-episodes", "5",
               "--workers", "1", "--out", str(out)]
    assert main([*options, "--markdown", str(md)]) == 0
    printed = capsys.readouterr().out
    run_dir = out / "pogostick-heavy_pogo-infogain-s0"
    last = load_results(run_dir)[-1]
    score = score_run(run_dir)[-1]
    assert (last.stage, last.jump_start) == ("heavy_pogo", None)  # the extras are off
    assert not list(run_dir.rglob("*.gif")) and not (run_dir / "forgetting.json").exists()
    steps, state = f"{last.env_steps:,}", "recovered" if last.recovered else "NOT recovered"
    assert f"[1/1] pogostick/heavy_pogo seed 0: {state} (eval {last.eval_success:.2f}), {steps} env steps, " \
           f"{last.learning_steps:,} RL steps" in printed
    n = int(last.recovered)
    world_row = ["pogostick", "1", "0", f"{n}/1", f"{int(n and not last.learning_steps)}/1", steps, steps,
                 str(last.experiments), str(last.experiments), str(last.planner_calls),
                 str(score.pre_precision), str(score.pre_recall), str(score.eff_precision), str(score.eff_recall)]
    assert "| " + " | ".join(world_row) + " |" in md.read_text()
    for cells in (world_row, [suite.ALL, *world_row[1:]]):
        assert all(cell in printed for cell in cells)
    assert f"{steps} [{steps}-{steps}]" in printed and "env steps median [min-max]" in printed
    text = md.read_text()
    assert text.startswith("Measured with `kb-agent bench suite --novelty heavy_pogo --seeds 1 --method infogain "
                           "--budget 60000 --episode-steps 40 --eval-episodes 5 --out ")
    assert "method infogain, 1 seed, budget 60,000 env steps per RL attempt, 5 evaluation episodes, kb-agent 0." in text

    # again: the run is complete, read back, not run; the same numbers as JSON
    assert main([*options, "--json"]) == 0
    again = capsys.readouterr()
    assert "complete before" in again.err
    found = json.loads(again.out)
    (run,) = found["runs"]
    assert (run["env_steps"], run["recovered"], run["pre_precision"]) == (
        last.env_steps, last.recovered, [score.pre_precision.hits, score.pre_precision.total])
    assert [w["label"] for w in found["worlds"]] == ["pogostick", suite.ALL]


@pytest.mark.slow
def test_the_extras_add_probes_and_change_no_measurement(tmp_path):
    """Slow (two runs in this process, about 20 s): the suite's check that RunConfig.extras
    only adds the probes around a stage."""
    (entry,) = suite.select(suite.shipped_suite(), names=["heavy_pogo"])
    off, on = (run_curriculum(entry.curriculum(), RunConfig(eval_episodes=5, extras=extras), tmp_path / str(extras))
               for extras in (False, True))
    assert [_measured(r) for r in off] == [_measured(r) for r in on]
    assert all(r.jump_start is None for r in off) and all(r.jump_start is not None for r in on)
    assert (tmp_path / "True" / "forgetting.json").is_file() and not (tmp_path / "False" / "forgetting.json").exists()
    assert len(list((tmp_path / "True").rglob("episode.gif"))) == 2 and not list((tmp_path / "False").rglob("*.gif"))


def _measured(result: StageResult) -> dict:
    return {k: v for k, v in vars(result).items() if k not in (*StageResult.MACHINE_DEPENDENT, "jump_start")}


def test_the_markdown_is_both_tables_after_the_command(tmp_path):
    a, b, everything = suite.by_world(ROWS)
    sheets = [bench.world_sheet([a, b, everything], _args()), bench.novelty_sheet(suite.by_novelty(ROWS))]
    text = bench.markdown(sheets, ROWS, "kb-agent bench suite --seeds 3")
    assert text.startswith("Measured with `kb-agent bench suite --seeds 3`.")
    assert text.count("|---|") == 2 and "| ALL | 5 | 1 | 3/5 | 2/5 | 30 | 100 |" in text
    assert "- a/x seed 0: boom" in text
