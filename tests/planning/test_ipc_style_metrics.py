"""Metrics UP refuses are left out of what it is given, and the plan says so in a warning."""

from __future__ import annotations

from dataclasses import replace

import pytest

from kb_agent.cli import main
from kb_agent.kb import Metric
from kb_agent.pddl import Source, read, read_dir
from kb_agent.planning import Planner, PlanResult, PlanStatus
from kb_agent.planning.planner import metric_warning
from tests.conftest import FIXTURES_DIR

IPC = FIXTURES_DIR / "pddl_ipc_style"
TOTAL_TIME = ("metric 'minimize (total-time)' dropped, planning without it: total-time needs durative actions, "
              "processes or events, and the domain has none")
TOTAL_COST = ("metric 'minimize (+ (total-cost) (value c1))' dropped, planning without it: "
              "the domain declares no function total-cost")


def test_the_warning_says_which_metric_is_dropped_and_why():
    assert metric_warning(read_dir(IPC / "total_time_metric")) == TOTAL_TIME
    assert metric_warning(read_dir(IPC / "undeclared_metric")) == TOTAL_COST


def test_metrics_up_takes_are_kept():
    kb = read_dir(IPC / "total_time_metric")
    for kept in ("(value c1)", "(* 2 (- (value c2)))", "5"):
        kb.set_task(replace(kb.task, metric=Metric("minimize", kept)))
        assert metric_warning(kb) is None, kept
    kb.set_task(replace(kb.task, metric=None))
    assert metric_warning(kb) is None
    folder = IPC / "total_time_metric"
    process = "  (:process tick :parameters () :precondition (and) :effect (and))\n  (:action bump"
    timed = Source((folder / "domain.pddl").read_text().replace("  (:action bump", process), "timed.pddl")
    assert metric_warning(read(timed, folder / "problem.pddl")) is None


@pytest.mark.parametrize("metric, sent", [
    (Metric("minimize", "(total-time)"), None),
    (Metric("minimize", "(value c1)"), "(:metric minimize (value c1))"),
])
def test_only_a_dropped_metric_is_left_out_of_the_problem_text(metric, sent, monkeypatch):
    kb = read_dir(IPC / "total_time_metric")
    kb.set_task(replace(kb.task, metric=metric))
    texts = []
    monkeypatch.setattr(Planner, "solve_text",
                        lambda self, d, p, k, alternative=None, refute=None, finish=None: texts.append(p) or PlanResult(PlanStatus.ERROR))
    result = Planner().solve(kb)
    metric_lines = [line.strip() for line in texts[0].splitlines() if ":metric" in line]
    assert metric_lines == ([sent] if sent else [])
    assert result.warnings == (() if sent else (TOTAL_TIME,))


def test_a_problem_ups_reader_refuses_for_its_metric_is_planned_with_the_warning():
    kb = read_dir(IPC / "undeclared_metric")
    planner = Planner(timeout=30)
    result = planner.solve(kb)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.warnings == (TOTAL_COST,)
    assert kb.validate_plan(result.as_pairs())
    again = planner.solve(kb)
    assert again.cached and again.warnings == (TOTAL_COST,)


@pytest.mark.parametrize("command, folder, warning", [
    ("plan", "undeclared_metric", TOTAL_COST),
    ("check", "total_time_metric", TOTAL_TIME),
])
def test_plan_and_check_print_each_warning_on_one_line(command, folder, warning, capsys):
    assert main([command, str(IPC / folder), "--timeout", "30"]) == 0
    out, err = capsys.readouterr()
    assert [line for line in err.splitlines() if line.startswith("warning")] == [f"warning: {warning}"]
    assert "warning" not in out
