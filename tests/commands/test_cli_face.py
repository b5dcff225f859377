"""The command line as scripts and terminals meet it: --version, list, --json, shipped names,
tables that fit, defaults in the help, a closed pipe, an install hint that works."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys

import pytest

from kb_agent.cli import COMMANDS, build_parser, main
from kb_agent.commands import check as check_command
from kb_agent.planning.result import PlanResult, PlanStatus, PlanStep
from tests.conftest import POGOSTICK, ROOT

PYTHON = [sys.executable, "-m", "kb_agent"]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def test_version_prints_the_name_and_version(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith("kb-agent ") and out.split()[1][0].isdigit()


def test_list_names_the_shipped_domains_novelties_and_methods(capsys):
    from kb_agent.agent.methods import DEFAULT_METHOD, METHODS
    from kb_agent.resources import shipped_domains, shipped_novelties

    assert main(["list", "--json"]) == 0
    found = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in found["domains"]] == shipped_domains()
    assert [n["name"] for n in found["novelties"]] == shipped_novelties()
    assert all(n["description"] and n["world"] in shipped_domains() for n in found["novelties"])
    assert [m["name"] for m in found["methods"] if m["default"]] == [DEFAULT_METHOD]
    assert {m["name"] for m in found["methods"]} == set(METHODS)
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    assert f"{DEFAULT_METHOD} (default)" in text and all(name in text for name in shipped_novelties())


def test_plan_json_is_one_document_with_the_plan(capsys):
    """The one planner run of this file."""
    assert main(["plan", "pogostick", "--json"]) == 0
    out = capsys.readouterr().out
    result = json.loads(out)  # the whole of stdout is one JSON document
    assert result["status"] == "solved" and result["length"] == len(result["plan"]) == result["cost"] > 0
    assert all(step.startswith("(") for step in result["plan"]) and result["engine"]
    assert {"seconds", "message", "warnings"} <= set(result)


class TimedOut:
    """A planner that answers without an engine: no plan within its limit."""

    def __init__(self, engine, timeout, deadline=None):
        pass

    def solve(self, kb):
        return PlanResult(PlanStatus.TIMEOUT, (), "stub", 5.0, "no plan within the 5 s timeout")


class Wrong(TimedOut):
    def solve(self, kb):
        return PlanResult(PlanStatus.SOLVED, (PlanStep("craft_pogo_stick"),), "stub", 0.1)


@pytest.mark.parametrize(("planner", "status", "fault"), [(TimedOut, 3, "planning timeout"),
                                                         (Wrong, 1, "the plan does not validate")])
def test_check_json_says_what_is_wrong_with_the_same_exit_status(planner, status, fault, monkeypatch, capsys):
    monkeypatch.setattr(check_command, "Planner", planner)
    assert main(["check", "pogostick", "--json"]) == status
    found = json.loads(capsys.readouterr().out)
    assert found["round_trip"] is True and found["parsed"]["operators"] > 0
    assert found["fault"].startswith(fault)


def test_bad_input_with_json_is_one_line_on_stderr_and_nothing_on_stdout(capsys):
    assert main(["check", "no_such_domain", "--json"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "shipped domains" in err


def test_inspect_takes_a_shipped_domains_name(capsys):
    assert main(["inspect", "pogostick", "--json"]) == 0
    (stage,) = json.loads(capsys.readouterr().out)["stages"]
    assert stage["folder"] == str(POGOSTICK.resolve()) or stage["name"] == "pogostick"
    assert stage["operators"] and stage["changes"] is None


def run_dir(tmp_path):
    """A run's knowledge/: two whole stages, one half-written, one with no KB."""
    knowledge = tmp_path / "run" / "knowledge"
    for name in ("00_initial", "01_first", "02_second.tmp", "10_last"):
        shutil.copytree(POGOSTICK, knowledge / name)
    (knowledge / "03_empty").mkdir()
    return tmp_path / "run"


@pytest.mark.parametrize("where", ["run", "run/knowledge"])
def test_inspect_shows_every_stage_and_says_why_one_is_not_shown(tmp_path, capsys, where):
    run_dir(tmp_path)
    assert main(["inspect", str((tmp_path / where).resolve()), "--json"]) == 0
    out, err = capsys.readouterr()
    found = json.loads(out)
    assert [s["name"] for s in found["stages"]] == ["00_initial", "01_first", "10_last"]
    assert {s["folder"]: s["why"] for s in found["skipped"]} == {
        "02_second.tmp": "a stage being written, or left half-written by a kill", "03_empty": "no domain.pddl in it"}
    assert main(["inspect", str(tmp_path / where)]) == 0
    out, err = capsys.readouterr()
    assert "10_last: operators" in out and "not shown: 03_empty: no domain.pddl in it" in err


def summary(capsys, monkeypatch, columns: str | None) -> list[str]:
    from kb_agent.experiments.summary import print_summary
    from kb_agent.experiments.runner import StageResult

    if columns is None:
        monkeypatch.delenv("COLUMNS", raising=False)
    else:
        monkeypatch.setenv("COLUMNS", columns)
    learned = [f"operator_{k}_with_a_long_name" for k in range(8)]
    print_summary([StageResult(index=1, stage="a_stage", novelties=["a_stage"], method="infogain", seed=0,
                               learning_steps=0, learning_episodes=0, recovered=True, learned=learned,
                               eval_success=1.0, eval_episodes=100, wall_time=3.0, curves=[], operators=12, diff="",
                               env_steps=12345)])
    return capsys.readouterr().out.splitlines()


def test_a_table_fits_columns(capsys, monkeypatch):
    lines = summary(capsys, monkeypatch, "100")
    assert max(map(len, lines)) <= 100


def test_a_table_on_a_pipe_is_not_wrapped(capsys, monkeypatch):
    lines = summary(capsys, monkeypatch, None)  # pytest's capture is no terminal
    assert max(map(len, lines)) > 200  # the learned operators on the row's one line
    assert any("operator_0_with_a_long_name" in line and "operator_7_with_a_long_name" in line for line in lines)


def test_each_stages_kb_in_each_world_is_what_the_run_measured_and_no_more():
    """The diagonal is each stage's evaluation, right of it the next stage's jump-start, the
    last row the final KB's check; the rest was not measured. Backward transfer: the last row
    less the diagonal, averaged (the second world forgotten: (0 + (0.5 - 1)) / 2)."""
    from kb_agent.experiments.runner import StageResult
    from kb_agent.experiments.summary import backward_transfer, transfer_matrix

    def stage(index, name, rate, jump):
        return StageResult(index=index, stage=name, novelties=[], method="infogain", seed=0, learning_steps=0,
                           learning_episodes=0, recovered=True, learned=[], eval_success=rate, eval_episodes=10,
                           wall_time=1.0, curves=[], operators=1, diff="", jump_start=jump)

    results = [stage(0, "initial", 1.0, 1.0), stage(1, "a", 1.0, 0.0), stage(2, "b", 0.9, 0.2)]
    forgetting = {"00_initial": 1.0, "01_a": 0.5}
    assert transfer_matrix(results, forgetting) == [[1.0, 0.0, None], [None, 1.0, 0.2], [1.0, 0.5, 0.9]]
    assert backward_transfer(results, forgetting) == -0.25
    assert backward_transfer(results, None) is None and transfer_matrix(results, None)[2] == [None, None, 0.9]


def options_of(parser: argparse.ArgumentParser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from options_of(sub)
        elif action.option_strings and action.default not in (None, False, [], argparse.SUPPRESS):
            yield parser, action


def parsers():
    from kb_agent.commands._args import Parser
    from kb_agent.commands.bench import TARGETS

    for name in COMMANDS:
        yield name, build_parser([name])
    for target, (module, _) in TARGETS.items():
        parser = Parser(prog=f"kb-agent bench {target}")
        __import__(module, fromlist=["add_arguments"]).add_arguments(parser)
        yield f"bench {target}", parser


@pytest.mark.parametrize(("name", "parser"), list(parsers()), ids=lambda v: v if isinstance(v, str) else "")
def test_every_options_help_shows_its_default(name, parser):
    for owner, action in options_of(parser):
        help_text = owner.formatter_class(prog="x")._get_help_string(action)
        assert "default" in help_text, f"{name} {action.option_strings[0]}: no default in {help_text!r}"


@pytest.mark.parametrize(("command", "shown"), [
    ("run", ["(default: infogain)", "(default: 0)", "(default: 100)"]),
    ("demo", ["(default: infogain)", "(default: 20)"])])
def test_run_and_demo_help_show_method_seed_and_evaluation_defaults(command, shown, capsys):
    with pytest.raises(SystemExit):
        main([command, "-h"])
    text = " ".join(capsys.readouterr().out.split())
    assert all(default in text for default in shown)


@pytest.mark.parametrize("argv", [["list"], ["inspect", "domains/pogostick"]])
def test_a_reader_that_went_away_ends_the_command_quietly_with_0(argv):
    """The reader closes the pipe before the command writes (the command takes longer to start
    than this test to close it), as ``| head -1`` does after its line."""
    process = subprocess.Popen([*PYTHON, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV, cwd=ROOT)
    process.stdout.close()
    err = process.stderr.read()
    assert (process.wait(timeout=60), err) == (0, b"")


def test_the_ray_hint_names_an_install_that_works():
    from kb_agent.experiments.sweep import RAY_INSTALL

    assert "kb-agent[ray]" not in RAY_INSTALL and "pip install 'ray==" in RAY_INSTALL
    pinned = (ROOT / "pyproject.toml").read_text()
    assert RAY_INSTALL.split("'")[1] in pinned  # the version the ray extra pins
