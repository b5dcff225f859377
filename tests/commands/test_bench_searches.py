"""`kb-agent bench searches DIR` runs end to end on one shipped problem (its numbers are measured,
not asserted), and refuses a folder with no problem in one line, with exit status 2."""

from __future__ import annotations

import json
import shutil

from kb_agent.cli import main
from kb_agent.planning.engines import profile
from tests.conftest import POGOSTICK


def test_a_row_per_search_and_per_order(tmp_path, capsys):
    folder = tmp_path / "recorded" / "0123456789abcdef"
    folder.mkdir(parents=True)
    for name in ("domain.pddl", "problem.pddl"):
        shutil.copy(POGOSTICK / name, folder / name)
    assert main(["bench", "searches", str(tmp_path), "--timeout", "20"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == f"1 problems under {tmp_path}" and all(len(line) <= 100 for line in lines[1:])
    searches = profile("enhsp").searches
    rows = [line for line in lines if line.startswith("  sat-")]
    assert len(rows) == len(searches) + 6  # a row per search, then one per order of three
    assert sum("current" in line for line in lines) == 1


def test_json_holds_every_measurement(tmp_path, capsys):
    for name in ("domain.pddl", "problem.pddl"):
        shutil.copy(POGOSTICK / name, tmp_path / name)  # DIR itself is a problem folder
    assert main(["bench", "searches", str(tmp_path), "--json", "--limit", "1"]) == 0
    report = json.loads(capsys.readouterr().out)
    runs = report["problems"][0]["runs"]
    assert list(runs) == report["searches"] == list(profile("enhsp").searches)
    assert all(r["outcome"] == "solved" and r["plan_length"] > 0 for r in runs.values())
    assert [o["current"] for o in report["orders"]].count(True) == 1


def test_a_folder_without_problems_is_bad_input(tmp_path, capsys):
    (tmp_path / "only").mkdir()
    (tmp_path / "only" / "domain.pddl").write_text("(define (domain d))")
    for where in (tmp_path, tmp_path / "missing"):
        assert main(["bench", "searches", str(where)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and str(where) in err[0]


def test_an_order_stops_where_the_planner_would():
    from kb_agent.commands.bench.searches import orders

    def runs(**outcomes):
        return {"runs": {s: {"outcome": o, "seconds": 1.0} for s, o in outcomes.items()}}

    problems = [runs(a="unsolvable", b="solved"),  # a prunes: its "no plan" is not believed
                runs(a="timeout", b="unsolvable"),  # b proves it
                runs(a="error", b="solved")]  # the planner stops at an error
    found = {tuple(o["order"]): o for o in orders(problems, ("a", "b"), frozenset({"a"}))}
    assert (found["a", "b"]["seconds"], found["a", "b"]["unanswered"]) == (5.0, 1)
    assert (found["b", "a"]["seconds"], found["b", "a"]["unanswered"]) == (3.0, 0)
    assert found["a", "b"]["current"] and not found["b", "a"]["current"]
