"""Bad input and faults at the command line, as a hostile but realistic user meets them.

For every case: no traceback, the documented exit status (2: bad input), one line on stderr
that names the file or option at fault, and nothing written where validation failed.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from kb_agent.cli import main
from tests.conftest import POGOSTICK

BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join(['*' + a] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi"))


def domain_copy(tmp_path: Path, **files: str) -> Path:
    """The pogostick domain folder with some files replaced (name -> text)."""
    folder = tmp_path / "domain"
    shutil.copytree(POGOSTICK, folder)
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder


def replaced(folder_file: Path, old: str, new: str) -> str:
    text = folder_file.read_text()
    assert old in text
    return text.replace(old, new)


def run(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    err = capsys.readouterr().err
    return code, err


def assert_one_clean_line(code: int, err: str, wanted: str, status: int = 2) -> None:
    assert code == status, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert wanted in err, err


# --- options: refused before any work or write ---------------------------------------------

OPTIONS = [
    (["run", "pogostick", "--budget", "-5"], "--budget: must be >= 1"),
    (["run", "pogostick", "--budget", "lots"], "--budget: expected an integer"),
    (["run", "pogostick", "--eval-episodes", "0"], "--eval-episodes: must be >= 1"),
    (["run", "pogostick", "--eval-episodes", "-3"], "--eval-episodes: must be >= 1"),
    (["run", "pogostick", "--episode-steps", "0"], "--episode-steps: must be >= 1"),
    (["run", "pogostick", "--episodes", "0"], "--episodes: must be >= 1"),
    (["run", "pogostick", "--seed", "-1"], "--seed: must be >= 0"),
    (["run", "pogostick", "--method", "magic"], "--method: invalid choice"),
    (["plan", "pogostick", "--timeout", "0"], "--timeout: must be a finite number > 0"),
    (["plan", "pogostick", "--timeout", "-3"], "--timeout: must be a finite number > 0"),
    (["play", "pogostick", "--max-steps", "-1"], "--max-steps: must be >= 1"),
    (["play", "pogostick", "--seed", "-1"], "--seed: must be >= 0"),
    (["bench", "env", "--steps", "-5"], "--steps: must be >= 1"),
    (["bench", "her", "--final-eps", "2"], "--final-eps: must be in [0, 1]"),
    (["bench", "agent", "--seeds", "0"], "--seeds: must be >= 1"),
    (["demo", "--budget", "0"], "--budget: must be >= 1"),
]


@pytest.mark.parametrize("argv, wanted", OPTIONS, ids=[" ".join(a) for a, _ in OPTIONS])
def test_bad_options_are_refused_in_one_line(capsys, tmp_path, monkeypatch, argv, wanted):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert wanted in err and "see kb-agent" in err
    assert list(tmp_path.iterdir()) == []


# --- files: every kind of bad file, named -----------------------------------------------------


def test_pddl_that_is_not_utf8_names_file_and_line(capsys, tmp_path):
    folder = domain_copy(tmp_path)
    (folder / "domain.pddl").write_bytes((POGOSTICK / "domain.pddl").read_bytes().replace(b"; Crafting", b"; Caf\xe9"))
    assert_one_clean_line(*run(capsys, "plan", str(folder)), f"{folder / 'domain.pddl'}:1: not UTF-8 text")


def test_a_folder_where_a_file_is_expected(capsys, tmp_path):
    (tmp_path / "problem.pddl").mkdir()
    assert_one_clean_line(*run(capsys, "plan", str(POGOSTICK / "domain.pddl"), str(tmp_path / "problem.pddl")),
                          "is a folder, expected a file")


def test_a_mistyped_domain_writes_nothing(capsys, tmp_path):
    run_dir = tmp_path / "run"
    assert_one_clean_line(*run(capsys, "run", str(tmp_path / "pogostik"), "--run-dir", str(run_dir)),
                          "no such domain folder; shipped domains: bakery, pogostick, pottery, trading")
    assert not run_dir.exists()


def test_an_unknown_novelty_writes_nothing(capsys, tmp_path):
    run_dir = tmp_path / "run"
    code, err = run(capsys, "run", "pogostick", "--novelty", "axe_to_brake", "--run-dir", str(run_dir))
    assert_one_clean_line(code, err, "axe_to_brake: no such novelty in ")
    assert "shipped novelties: axe_to_break," in err
    assert not run_dir.exists()


def test_a_novelty_path_that_does_not_exist_writes_nothing(capsys, tmp_path):
    run_dir = tmp_path / "run"
    code, err = run(capsys, "run", "pogostick", "--novelty", "mine/axe.yaml", "--run-dir", str(run_dir))
    assert_one_clean_line(code, err, "mine/axe.yaml: file not found")
    assert not run_dir.exists()


def test_a_yaml_alias_bomb_is_refused(capsys, tmp_path):
    folder = domain_copy(tmp_path, **{"agent.yaml": BOMB})
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")),
                          "agent.yaml: expands to more than 100,000 YAML nodes")
    assert not (tmp_path / "run").exists()


def test_an_executor_naming_an_action_the_world_lacks(capsys, tmp_path):
    text = replaced(POGOSTICK / "agent.yaml", 'craft_stick: ["craft_stick"]', 'craft_stick: ["craft_stik"]')
    folder = domain_copy(tmp_path, **{"agent.yaml": text})
    code, err = run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run"))
    assert_one_clean_line(code, err, "agent.yaml [executors.craft_stick]: 'craft_stik' names no action of the world")
    assert not (tmp_path / "run").exists()


def test_an_executor_for_an_operator_the_domain_lacks(capsys, tmp_path):
    text = replaced(POGOSTICK / "agent.yaml", 'break: ["break"]', 'break: ["break"]\n  smash: ["break"]')
    folder = domain_copy(tmp_path, **{"agent.yaml": text})
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")),
                          "agent.yaml [executors]: smash is not an operator of the domain")


def test_an_operator_without_an_executor(capsys, tmp_path):
    text = replaced(POGOSTICK / "agent.yaml", '  break: ["break"]\n', "")
    folder = domain_copy(tmp_path, **{"agent.yaml": text})
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")),
                          "agent.yaml [executors]: no executor for operator(s) break")


@pytest.mark.parametrize("old, new, wanted", [
    ("width: 12", "width: 10000", "world.yaml [map.width]: Input should be less than or equal to 200"),
    ("{count: 5,", "{count: 99,", "world.yaml [entities]: map too small"),
])
def test_world_files_that_ask_for_the_impossible(capsys, tmp_path, old, new, wanted):
    text = replaced(POGOSTICK / "world.yaml", old, new)
    folder = domain_copy(tmp_path, **{"world.yaml": text})
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")), wanted)
    assert not (tmp_path / "run").exists()


def test_a_map_too_crowded_to_reach_every_entity(capsys, tmp_path):
    text = replaced(POGOSTICK / "world.yaml", "{count: 5,", "{count: 90,")
    folder = domain_copy(tmp_path, **{"world.yaml": text})
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")),
                          "the map is too crowded")
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("text, wanted", [
    ("domain: pogostick\nstages:\n  - novelty: axe_to_break\n    episodes: 0\n",
     "curriculum.yaml [stages.0.episodes]: Input should be greater than or equal to 1"),
    ("domain: pogostick\nstages: []\n", "curriculum.yaml [stages]"),
    ("domain: pogostick\nstages:\n  - novelty: fire\nstage: 1\n", "curriculum.yaml [stage]: Extra inputs are not permitted"),
    ("domain: nowhere\nstages:\n  - novelty: fire\n", "curriculum.yaml [domain]: no such domain folder"),
    ("domain: [pogostick\n", "curriculum.yaml:2: not valid YAML"),
])
def test_bad_curriculum_files(capsys, tmp_path, text, wanted):
    (tmp_path / "curriculum.yaml").write_text(text)
    code, err = run(capsys, "run", "--curriculum", str(tmp_path / "curriculum.yaml"), "--run-dir", str(tmp_path / "r"))
    assert_one_clean_line(code, err, wanted)
    assert not (tmp_path / "r").exists()


# --- run directories ----------------------------------------------------------------------


def quick_run(run_dir: Path, *more: str) -> list[str]:
    return ["run", "pogostick", "--novelty", "double_logs", "--episodes", "1", "--eval-episodes", "2",
            "--quiet", "--run-dir", str(run_dir), *more]


def test_a_run_directory_that_is_a_file(capsys, tmp_path):
    (tmp_path / "run").write_text("not a folder")
    assert_one_clean_line(*run(capsys, *quick_run(tmp_path / "run")), "is a file, expected a run directory")


def test_a_config_file_cut_short(capsys, tmp_path):
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "config.json").write_text('{"curriculum": {"domain": ')
    assert_one_clean_line(*run(capsys, *quick_run(tmp_path / "run"), "--resume"), "config.json:1:27: not valid JSON")


def test_a_torn_metrics_line_and_a_missing_stage_folder_resume(capsys, tmp_path):
    run_dir = tmp_path / "run"
    assert main(quick_run(run_dir)) == 0
    metrics = run_dir / "metrics.jsonl"
    lines = metrics.read_text().splitlines()
    metrics.write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2])  # a kill during the append
    assert main(["report", str(run_dir), "--out", str(tmp_path / "r.html")]) == 0
    assert main(quick_run(run_dir, "--resume")) == 0
    # the stages, then the final KB's check
    assert [json.loads(x).get("stage") for x in metrics.read_text().splitlines()] == ["initial", "double_logs", None]
    capsys.readouterr()
    shutil.rmtree(run_dir / "knowledge" / "00_initial")  # a middle stage lost: refused, no record is dropped
    before = metrics.read_text()
    assert_one_clean_line(*run(capsys, *quick_run(run_dir, "--resume")), "stage 0 (initial) has no folder")
    assert metrics.read_text() == before


def test_another_configuration_is_refused_not_mixed(capsys, tmp_path):
    run_dir = tmp_path / "run"
    assert main(quick_run(run_dir)) == 0
    capsys.readouterr()
    before = (run_dir / "metrics.jsonl").read_text()
    assert_one_clean_line(*run(capsys, *quick_run(run_dir, "--resume", "--seed", "3")),
                          "holds a run with another configuration")
    assert (run_dir / "metrics.jsonl").read_text() == before


def test_a_report_over_a_folder_and_onto_a_full_disk(capsys, tmp_path):
    run_dir = tmp_path / "run"
    assert main(quick_run(run_dir)) == 0
    capsys.readouterr()
    (tmp_path / "out.html").mkdir()
    assert_one_clean_line(*run(capsys, "report", str(run_dir), "--out", str(tmp_path / "out.html")),
                          "out.html: is a folder, expected an HTML file to write")
    if Path("/dev/full").exists():
        assert_one_clean_line(*run(capsys, "report", str(run_dir), "--out", "/dev/full"),
                              "No space left on device")


def test_a_corrupt_checkpoint_is_refused_clearly(capsys, tmp_path):
    folder = domain_copy(tmp_path)
    text = (folder / "domain.pddl").read_text().replace(
        "(define (domain pogostick)", ";;@ meta operator break executor executors/break.pt\n(define (domain pogostick)")
    (folder / "domain.pddl").write_text(text)
    (folder / "executors").mkdir()
    (folder / "executors" / "break.pt").write_bytes(b"not a checkpoint")
    assert_one_clean_line(*run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run")), "break.pt")
