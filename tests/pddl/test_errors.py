"""Malformed PDDL gets one clear message: file, line, column, what is wrong."""

from __future__ import annotations

import pytest

from kb_agent.cli import main
from kb_agent.errors import SourceError
from kb_agent.pddl import read

GOOD_PROBLEM = "(define (problem p) (:domain d) (:objects a - thing) (:init (ready a)) (:goal (done a)))\n"


def domain(body: str) -> str:
    return ("(define (domain d)\n  (:requirements :typing)\n  (:types thing)\n"
            "  (:predicates (ready ?x - thing) (done ?x - thing))\n" + body + ")\n")


CASES = {
    "unbalanced_open": (domain("  (:action go :parameters (?x - thing)\n    :effect (done ?x)\n"
                               "  (:action stay :parameters () :effect (and))\n"),
                        5, 3, "unbalanced '(': this list is not closed before the :action section at line 7"),
    "unclosed_at_end": ("(define (domain d)\n  (:predicates (p))\n", 1, 1, "unbalanced '('"),
    "unbalanced_close": (domain("  (:action go :parameters (?x - thing) :effect (done ?x)))\n"), 6, 1, "unbalanced ')'"),
    "undefined_predicate": (domain("  (:action go :parameters (?x - thing)\n    :precondition (shiny ?x) :effect (done ?x))\n"),
                            6, 20, "undefined predicate 'shiny'"),
    "undefined_type": (domain("  (:action go :parameters (?x - gadget) :effect (done ?x))\n"),
                       5, 33, "undefined type 'gadget'"),
    "wrong_arity": (domain("  (:action go :parameters (?x - thing) :effect (done ?x ?x))\n"),
                    5, 48, "predicate 'done' takes 1 argument(s), got 2"),
    "undefined_variable": (domain("  (:action go :parameters (?x - thing) :effect (done ?y))\n"),
                           5, 54, "undefined variable ?y"),
    "undefined_constant": (domain("  (:action go :parameters () :effect (done rock))\n"),
                           5, 44, "undefined object 'rock'"),
}


@pytest.mark.parametrize("name", CASES)
def test_domain_errors_name_file_line_column(name, tmp_path):
    text, line, column, message = CASES[name]
    path = tmp_path / "domain.pddl"
    path.write_text(text)
    (tmp_path / "problem.pddl").write_text(GOOD_PROBLEM)
    with pytest.raises(SourceError) as caught:
        read(path, tmp_path / "problem.pddl")
    err = caught.value
    assert (err.file, err.line, err.column) == (str(path), line, column), str(err)
    assert message in str(err)


def test_problem_errors_name_the_problem_file(tmp_path):
    (tmp_path / "domain.pddl").write_text(domain(""))
    (tmp_path / "problem.pddl").write_text(GOOD_PROBLEM.replace("(ready a)", "(ready b)"))
    with pytest.raises(SourceError, match=r"problem.pddl:1:\d+: undefined object 'b'"):
        read(tmp_path / "domain.pddl", tmp_path / "problem.pddl")


def test_cli_reports_bad_pddl_with_exit_2_and_no_traceback(tmp_path, capsys):
    text, line, column, message = CASES["undefined_predicate"]
    (tmp_path / "domain.pddl").write_text(text)
    (tmp_path / "problem.pddl").write_text(GOOD_PROBLEM)
    assert main(["plan", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"kb-agent: {tmp_path / 'domain.pddl'}:{line}:{column}: {message}"
    assert "Traceback" not in err


def test_cli_missing_file_says_which(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nowhere.pddl"), str(tmp_path / "p.pddl")]) == 2
    assert "nowhere.pddl: no such file or folder" in capsys.readouterr().err
    (tmp_path / "domain.pddl").write_text(domain(""))
    assert main(["plan", str(tmp_path)]) == 2
    assert "problem.pddl: file not found" in capsys.readouterr().err
