"""Run directories under hostile use: two writers at once, a config.json edited by hand, a
metrics record of the wrong type, a report's files, paths a knowledge folder names, a
transition log that expands without end, and options that mean two things.

Run directories are made by hand (a record per stage, each stage's folder a copy of the
domain), so no test here plans."""

from __future__ import annotations

import base64
import gzip
import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import asdict
from pathlib import Path

import pytest

from kb_agent.cli import main
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.rundir import StageResult, stage_dir
from kb_agent.experiments.runner import RunConfig, identity, run_curriculum
from tests.conftest import POGOSTICK, ROOT
from tests.test_bad_input import assert_one_clean_line, domain_copy, run

CURRICULUM = from_novelties(POGOSTICK, ["double_logs"], episodes=1)
CONFIG = RunConfig(eval_episodes=2)


def record(index: int, stage: str, novelties: list[str], **changes) -> dict:
    result = StageResult(index, stage, novelties, CONFIG.method, CONFIG.seed, 0, 0, True, [], 1.0,
                         CONFIG.eval_episodes, 0.5, [[(0, 0.0), (10, 1.0)]], 7, "", env_steps=10, jump_start=1.0)
    return {**asdict(result), **changes}


def finished_run(run_dir: Path, curriculum=CURRICULUM, records: list[dict] | None = None) -> Path:
    """A run directory as a finished run of ``curriculum`` leaves it (knowledge: the domain)."""
    run_dir.mkdir(parents=True)
    (run_dir / "config.json").write_text(json.dumps(identity(curriculum, CONFIG), indent=2) + "\n")
    if records is None:
        records = [record(i, s.label, curriculum.novelties_at(i)) for i, s in enumerate(curriculum.stages)]
    (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    for r in records:
        shutil.copytree(POGOSTICK, stage_dir(run_dir, r["index"], r["stage"]))
    return run_dir


def contents(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


# --- 1. one writer per run directory ---------------------------------------------------------


def test_a_second_writer_of_a_run_directory_is_refused_and_writes_nothing(tmp_path):
    from kb_agent.experiments.rundir import RunLock

    run_dir = finished_run(tmp_path / "run")
    # another process holds the lock as a writer does: flock on run_dir/lock, its pid in it
    holder = subprocess.Popen(
        [sys.executable, "-c", "import fcntl, os, sys; fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT);"
         "fcntl.flock(fd, fcntl.LOCK_EX); os.write(fd, b'%d\\n' % os.getpid()); print('held', flush=True);"
         "sys.stdin.read()", str(run_dir / "lock")], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "held\n"
        before = contents(run_dir)
        with pytest.raises(KBAgentError, match=f"run directory {run_dir} is in use by process {holder.pid}$"):
            run_curriculum(CURRICULUM, CONFIG, run_dir, resume=True)
        assert contents(run_dir) == before
    finally:
        holder.stdin.close()
        holder.wait(10)
    RunLock(run_dir).release()  # the kernel let go of the lock with the process that held it


def test_the_command_line_refuses_a_run_directory_in_use_with_exit_2(capsys, tmp_path):
    from kb_agent.experiments.rundir import RunLock

    run_dir = tmp_path / "run"
    run_dir.mkdir()
    with RunLock(run_dir):  # another open file: flock refuses it even within one process
        before = contents(run_dir)
        code, err = run(capsys, "run", "pogostick", "--novelty", "double_logs", "--run-dir", str(run_dir))
        assert_one_clean_line(code, err, f"run directory {run_dir} is in use by process {os.getpid()}")
        assert contents(run_dir) == before and not (run_dir / "config.json").exists()


def test_two_runs_at_once_on_one_directory_the_second_refused_the_first_as_a_lone_run(capsys, tmp_path):
    """A real run holds its directory; a second ``run`` on it meanwhile is refused and writes
    nothing, and the first ends with the metrics and knowledge of the same run alone."""
    argv = ["run", "pogostick", "--eval-episodes", "2", "--quiet", "--resume"]  # two resumes, as a user would
    shared, lone = tmp_path / "shared", tmp_path / "lone"
    first = subprocess.Popen([sys.executable, "-m", "kb_agent", *argv, "--run-dir", str(shared)], cwd=ROOT,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        while first.poll() is None and not (shared / "lock").is_file():
            time.sleep(0.05)
        while first.poll() is None and not (shared / "lock").read_text().strip():
            time.sleep(0.05)  # the lock is taken, then its holder's pid written
        assert first.poll() is None, "the first run ended before the second could try"
        code, err = run(capsys, *argv, "--run-dir", str(shared))
        assert_one_clean_line(code, err, f"run directory {shared} is in use by process {first.pid}")
        assert first.wait(300) == 0, first.stderr.read()
    finally:
        first.kill()
    assert main([*argv, "--run-dir", str(lone)]) == 0
    capsys.readouterr()
    same = lambda d: [{k: v for k, v in json.loads(line).items() if k not in StageResult.MACHINE_DEPENDENT}  # noqa: E731
                      for line in (d / "metrics.jsonl").read_text().splitlines()]
    assert same(shared) == same(lone)
    knowledge = lambda d: {str(p.relative_to(d)): p.read_text() for p in sorted((d / "knowledge").rglob("*.pddl"))}  # noqa: E731
    assert knowledge(shared) == knowledge(lone)


# --- 2. a resume never deletes a record -------------------------------------------------------


def test_a_config_json_edited_to_another_run_is_refused_and_no_record_is_deleted(tmp_path):
    run_dir = finished_run(tmp_path / "run")
    other = from_novelties(POGOSTICK, ["chest"], episodes=1)
    (run_dir / "config.json").write_text(json.dumps(identity(other, CONFIG), indent=2) + "\n")  # by hand
    before = contents(run_dir)
    with pytest.raises(SourceError) as caught:
        run_curriculum(other, CONFIG, run_dir, resume=True)
    assert (caught.value.file, caught.value.line, caught.value.field) == (str(run_dir / "metrics.jsonl"), 2, "stage")
    assert "'double_logs' where this run has 'chest'" in str(caught.value)
    assert contents(run_dir) == before


def test_another_configuration_names_the_setting_that_differs(tmp_path):
    run_dir = finished_run(tmp_path / "run")
    with pytest.raises(KBAgentError, match=r"another configuration \(config.eval_episodes: 2 in config.json, 3 now\)"):
        run_curriculum(CURRICULUM, RunConfig(eval_episodes=3), run_dir, resume=True)


@pytest.mark.parametrize("damage, wanted", [
    ("folder", "stage 0 (initial) has no folder"),
    ("duplicate", "a record past the curriculum's 2 stages"),
    ("seed", "[seed]: 4 where this run has 0"),
])
def test_records_a_resume_would_have_to_drop_are_refused(tmp_path, damage, wanted):
    records = [record(0, "initial", []), record(1, "double_logs", ["double_logs"])]
    if damage == "duplicate":  # what two writers at once left behind
        records.append(records[1])
    if damage == "seed":
        records[1]["seed"] = 4
    run_dir = finished_run(tmp_path / "run", records=records[:2])
    (run_dir / "metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    if damage == "folder":
        shutil.rmtree(stage_dir(run_dir, 0, "initial"))
    before = contents(run_dir)
    with pytest.raises(SourceError, match=wanted.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        run_curriculum(CURRICULUM, CONFIG, run_dir, resume=True)
    assert contents(run_dir) == before


# --- 3. a report writes the file named, and nothing else ---------------------------------------


def test_a_report_is_one_self_contained_file_beside_which_nothing_is_overwritten(capsys, tmp_path):
    run_dir = finished_run(tmp_path / "run")
    (stage_dir(run_dir, 0, "initial") / "graph.png").write_bytes(b"\x89PNG as inspect --graph drew it")
    out_dir = tmp_path / "mine"
    out_dir.mkdir()
    (out_dir / "learning_curves.png").write_bytes(b"my own picture")
    runs_before = contents(run_dir)
    assert main(["report", str(run_dir), "--out", str(out_dir / "x.html")]) == 0
    assert contents(out_dir).keys() == {"learning_curves.png", "x.html"}
    assert (out_dir / "learning_curves.png").read_bytes() == b"my own picture"
    assert contents(run_dir) == runs_before  # no graph.png left in the run's folders
    page = (out_dir / "x.html").read_text()
    assert page.count("src='data:image/png;base64,") == 5  # three plots and each stage's graph
    assert base64.b64encode(b"\x89PNG as inspect --graph drew it").decode() in page  # one drawn before: as it is
    assert "learning_curves.png" not in page


def test_a_report_onto_a_full_disk_is_one_line_naming_the_path(capsys, tmp_path):
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full here")
    run_dir = finished_run(tmp_path / "run", records=[record(0, "initial", [])])
    shutil.rmtree(run_dir / "knowledge")  # nothing to draw: the test is of the write
    assert_one_clean_line(*run(capsys, "report", str(run_dir), "--out", "/dev/full"),
                          "/dev/full: cannot write the report: No space left on device")


# --- 4. metrics records are validated --------------------------------------------------------


def test_a_string_where_a_number_belongs_names_file_line_and_field(capsys, tmp_path):
    run_dir = finished_run(tmp_path / "run", records=[record(0, "initial", []),
                                                      record(1, "double_logs", ["double_logs"], eval_success="high")])
    before = contents(run_dir)
    wanted = f"{run_dir / 'metrics.jsonl'}:2 [eval_success]: not a stage record"
    assert_one_clean_line(*run(capsys, "report", str(run_dir), "--out", str(tmp_path / "r.html")), wanted)
    assert not (tmp_path / "r.html").exists()
    with pytest.raises(SourceError, match=r"metrics.jsonl:2 \[eval_success\]"):
        run_curriculum(CURRICULUM, CONFIG, run_dir, resume=True)
    assert contents(run_dir) == before


@pytest.mark.parametrize("changes, field", [({"curves": [[["a", 1.0]]]}, "curves.0.0.0"),
                                            ({"recovered": 1}, "recovered"), ({"colour": "red"}, "colour")])
def test_other_bad_records_name_their_field(tmp_path, changes, field):
    from kb_agent.experiments.rundir import load_results

    run_dir = finished_run(tmp_path / "run", records=[record(0, "initial", [], **changes)])
    with pytest.raises(SourceError) as caught:
        load_results(run_dir)
    assert (caught.value.line, caught.value.field) == (1, field)


# --- 5, 6. play: a bad --record and an unknown action, before the episode, on stderr -----------


def test_play_refuses_a_recording_it_cannot_write_before_playing(capsys, tmp_path):
    code, err = run(capsys, "play", "pogostick", "--actions", "break", "--record", str(tmp_path / "ep.txt"))
    assert_one_clean_line(code, err, f"{tmp_path / 'ep.txt'}: --record: expected a .gif or a .png file")
    code = main(["play", "pogostick", "--actions", "break", "--record", str(tmp_path / "no" / "ep.gif")])
    captured = capsys.readouterr()
    assert_one_clean_line(code, captured.err, f"{tmp_path / 'no'}: --record: no such folder")
    assert captured.out == "" and list(tmp_path.iterdir()) == []


def test_play_says_an_unknown_action_on_stderr(capsys):
    code = main(["play", "pogostick", "--actions", "break; jump"])
    captured = capsys.readouterr()
    assert_one_clean_line(code, captured.err, "--actions: unknown action 'jump'; the world's actions are")
    assert "unknown action" not in captured.out


# --- 7. paths a knowledge folder names stay in it ---------------------------------------------


def with_executor(tmp_path: Path, path: str) -> Path:
    folder = domain_copy(tmp_path)
    text = (folder / "domain.pddl").read_text()
    (folder / "domain.pddl").write_text(f";;@ meta operator break executor {path}\n" + text)
    return folder


@pytest.mark.parametrize("path", ["/etc/passwd", "../../outside.pt", "executors/../../outside.pt"])
def test_an_executor_path_outside_the_domain_folder_is_refused(capsys, tmp_path, path):
    folder = with_executor(tmp_path, path)
    (tmp_path / "outside.pt").write_bytes(b"not ours")
    code, err = run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run"))
    assert_one_clean_line(code, err, f"{folder / 'domain.pddl'}:1: bad ;;@ annotation")
    assert repr(path) in err and not (tmp_path / "run").exists()


def test_an_executor_reached_through_a_link_out_of_the_folder_is_refused(capsys, tmp_path):
    folder = with_executor(tmp_path, "executors/break.pt")
    (tmp_path / "outside.pt").write_bytes(b"not ours")
    (folder / "executors").mkdir()
    (folder / "executors" / "break.pt").symlink_to(tmp_path / "outside.pt")
    code, err = run(capsys, "run", str(folder), "--run-dir", str(tmp_path / "run"))
    assert_one_clean_line(code, err, f"{folder / 'domain.pddl'}: 'executors/break.pt' is outside {folder}")


# --- 8. a transition log that expands without end ----------------------------------------------


def test_a_transition_log_expanding_past_the_limit_is_refused(tmp_path, monkeypatch):
    from kb_agent import files
    from kb_agent.agent.action_models.log import TransitionLog

    TransitionLog().save(tmp_path / "small.json.gz")
    assert TransitionLog.load(tmp_path / "small.json.gz").era == TransitionLog().era  # under the limit: read
    monkeypatch.setattr(files, "MAX_EXPANDED", 2**20)
    bomb = tmp_path / "transitions.json.gz"
    with gzip.open(bomb, "wb") as f:
        f.write(b" " * (3 * 2**20))  # 3 MiB of blanks: a few KiB compressed
    assert bomb.stat().st_size < 2**15
    with pytest.raises(SourceError, match="expands to more than 1 MiB") as caught:
        TransitionLog.load(bomb)
    assert caught.value.file == str(bomb)
    with gzip.open(bomb, "wb") as f:
        f.write(b"{}")
    bomb.write_bytes(bomb.read_bytes()[:-6])  # cut short
    with pytest.raises(KBAgentError, match="not a transition log"):
        TransitionLog.load(bomb)


# --- 9. options that mean two things -----------------------------------------------------------


@pytest.mark.parametrize("extra, named", [(["pogostick"], "DOMAIN"), (["--novelty", "fire"], "--novelty"),
                                          (["--episodes", "5"], "--episodes"),
                                          (["--confirm-episodes", "0"], "--confirm-episodes")])
def test_a_curriculum_with_options_it_already_gives_is_refused(capsys, tmp_path, monkeypatch, extra, named):
    monkeypatch.chdir(tmp_path)
    curriculum = ROOT / "examples" / "pogostick_curriculum.yaml"
    code, err = run(capsys, "run", "--curriculum", str(curriculum), *extra, "--run-dir", str(tmp_path / "run"))
    assert_one_clean_line(code, err, f"drop {named} or --curriculum")
    assert list(tmp_path.iterdir()) == []
