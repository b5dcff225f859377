"""$KB_AGENT_RECORD_PROBLEMS: the problems the engine is asked about kept once as files, and a
directory that cannot be written never in planning's way."""

from __future__ import annotations

import hashlib
import warnings

import pytest

from kb_agent.planning import Planner
from kb_agent.planning.recording import RECORD_VARIABLE, ProblemRecorder


def test_a_solve_records_its_pair_once_and_a_cached_repeat_nothing(pogostick_kb, tmp_path, monkeypatch):
    monkeypatch.setenv(RECORD_VARIABLE, str(tmp_path))
    planner = Planner(timeout=30)
    assert planner.solve(pogostick_kb).solved
    [folder] = tmp_path.iterdir()
    domain, problem = (folder / "domain.pddl").read_text(), (folder / "problem.pddl").read_text()
    assert folder.name == hashlib.sha256((domain + problem).encode()).hexdigest()[:16]
    assert "(define (domain" in domain and "(define (problem" in problem
    assert sorted(p.name for p in folder.iterdir()) == ["domain.pddl", "problem.pddl"]
    for kept in folder.iterdir():
        kept.unlink()
    folder.rmdir()
    assert planner.solve(pogostick_kb).cached
    assert list(tmp_path.iterdir()) == []  # a cached answer asked no engine


def test_a_pair_is_written_once(tmp_path):
    recorder = ProblemRecorder(tmp_path)
    recorder.record("(define (domain d))", "(define (problem p))")
    [folder] = tmp_path.iterdir()
    (folder / "problem.pddl").write_text("kept")
    recorder.record("(define (domain d))", "(define (problem p))")
    assert (folder / "problem.pddl").read_text() == "kept"


def test_an_unwritable_directory_warns_once_and_records_nothing(tmp_path):
    blocked = tmp_path / "a_file"
    blocked.write_text("")
    recorder = ProblemRecorder(blocked / "corpus")
    with pytest.warns(UserWarning, match=RECORD_VARIABLE):
        recorder.record("(define (domain d))", "(define (problem p))")
    assert recorder.failed
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a second warning would raise
        recorder.record("(define (domain e))", "(define (problem q))")
    assert not (blocked / "corpus").exists()
