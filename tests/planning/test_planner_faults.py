"""Faithful planner statuses: a wall-clock timeout that leaves no engine running, an engine
crash reported as an error (not as "unsolvable"), an unknown engine named, and one exit
status per outcome on the command line."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import pytest

from kb_agent.cli import main
from kb_agent.pddl import read, read_dir
from kb_agent.planning import Planner, PlanStatus, up_bridge
from kb_agent.planning.engines import profile
from kb_agent.planning.result import EXIT_STATUS
from tests.conftest import FIXTURES, POGOSTICK, ROOT

needs_proc = pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads the process table from /proc")

# ENHSP's parser throws on a negated forall (UP reads it fine), logs the exception and exits 0:
# UP alone calls that UNSOLVABLE_PROVEN
NEGATED_FORALL = ("""(define (domain negated-forall)
  (:requirements :typing :universal-preconditions :negative-preconditions)
  (:types thing mark)
  (:predicates (done ?x - thing) (marked ?m - mark))
  (:action finish :parameters (?x - thing)
    :precondition (not (forall (?m - mark) (marked ?m)))
    :effect (done ?x)))""", """(define (problem negated-forall-1) (:domain negated-forall)
  (:objects a - thing m - mark) (:init) (:goal (done a)))""")
# ENHSP's grammar has `start` as a keyword: a syntax error, exit status 1, spread over lines
START_ACTION = ("""(define (domain switch) (:requirements :strips) (:predicates (on))
  (:action start :parameters () :precondition (not (on)) :effect (on)))""",
                """(define (problem switch-1) (:domain switch) (:init) (:goal (on)))""")
# the switch is either on or off: reachable each, relaxed, so only the engine's search proves it
CONTRADICTION = ("""(define (domain toggle) (:requirements :strips :negative-preconditions) (:predicates (on) (off))
  (:action flip :parameters () :precondition (off) :effect (and (on) (not (off)))))""",
                 """(define (problem toggle-1) (:domain toggle) (:init (off)) (:goal (and (on) (off))))""")
# nothing achieves the key: the relaxation proves it, before any engine

LOCKED = ("""(define (domain locked) (:requirements :strips) (:predicates (open) (key))
  (:action unlock :parameters () :precondition (key) :effect (open)))""",
          """(define (problem locked-1) (:domain locked) (:init) (:goal (open)))""")


def ticks(counters: int) -> tuple[str, str]:
    """Counters that only go up by 2 to 1000, and a goal of 7: unreachable, but the relaxed
    heuristic does not see it, so ENHSP searches (10 counters: for far longer than a test
    lasts). Many counters make UP's own reading and writing take seconds."""
    domain = """(define (domain ticks) (:requirements :typing :numeric-fluents) (:types counter)
  (:functions (value ?c - counter) (limit))
  (:action tick :parameters (?c - counter)
    :precondition (<= (+ (value ?c) 2) (limit)) :effect (increase (value ?c) 2)))"""
    names = " ".join(f"c{i}" for i in range(counters))
    values = " ".join(f"(= (value c{i}) 0)" for i in range(counters))
    return domain, f"""(define (problem ticks-{counters}) (:domain ticks) (:objects {names} - counter)
  (:init (= (limit) 1000) {values}) (:goal (= (value c0) 7)))"""


def write_pddl(folder: Path, texts: tuple[str, str]) -> list[str]:
    """The domain and problem text as files in ``folder``; their paths, as CLI arguments."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "domain.pddl").write_text(texts[0])
    (folder / "problem.pddl").write_text(texts[1])
    return [str(folder / "domain.pddl"), str(folder / "problem.pddl")]


def _stat(pid: int) -> list[str]:
    """/proc/<pid>/stat after the command name: [state, parent pid, ...]; [] once it is gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return []


# where each backend's engine runs: a java process of its own, or the worker that hosts the JVM
ENGINE_MARK = {"up": b"enhsp", "warm": b"_serve"}


def engine_alive(pid: int, mark: bytes = b"enhsp") -> bool:
    """Whether ``pid`` is still a running (not zombie) process whose command line holds ``mark``."""
    try:
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return False
    return mark in cmdline and _stat(pid)[:1] not in ([], ["Z"])


def engines_below(root: int, mark: bytes = b"enhsp") -> set[int]:
    """The running engine processes that descend from process ``root`` (other runs' are not ours)."""
    engines = {int(e.name) for e in Path("/proc").iterdir() if e.name.isdigit() and engine_alive(int(e.name), mark)}
    return {pid for pid in engines if root in _ancestors(pid)}


def _ancestors(pid: int) -> list[int]:
    """The parent, grandparent, ... of ``pid`` up to init."""
    chain = []
    while pid > 1:
        pid = int((_stat(pid) or ["", "0"])[1])
        chain.append(pid)
    return chain


def all_gone(pids: set[int], within: float = 1.0, mark: bytes = b"enhsp") -> bool:
    """Whether every process of ``pids`` has ended, allowing ``within`` s for SIGKILL to land."""
    end = time.monotonic() + within
    while any(engine_alive(p, mark) for p in pids) and time.monotonic() < end:
        time.sleep(0.02)
    return not any(engine_alive(p, mark) for p in pids)


class EngineWatch:
    """Collects the engine processes below ``root`` while the block runs (polled every 20 ms)."""

    def __init__(self, root: int, mark: bytes = b"enhsp"):
        self.root, self.mark, self.seen, self._done = root, mark, set(), threading.Event()
        self._thread = threading.Thread(target=self._poll, daemon=True)

    def _poll(self) -> None:
        while not self._done.wait(0.02):
            self.seen |= engines_below(self.root, self.mark)

    def __enter__(self) -> EngineWatch:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._done.set()
        self._thread.join()


@pytest.fixture
def warm_worker():
    """The planner worker started (UP imported) before a test's clock runs: an engine name UP
    does not have is answered without a JVM."""
    assert up_bridge.solve("", "", "warm-up", 60)[0] is PlanStatus.UNAVAILABLE


def test_a_workers_start_is_not_counted_against_the_first_requests_timeout():
    """A new worker's start (UP's import, the JVM for a warm request) takes seconds; a request
    with a 0.5 s timeout still gets its answer, and a start past STARTUP is a timeout that
    says so, with the worker stopped."""
    from kb_agent.planning import worker as worker_module

    fresh = worker_module.Worker()
    try:
        status, _, message = fresh.solve(("warm", "", "", "warm-up", 0.5, ""), 0.5)
        assert status is PlanStatus.UNAVAILABLE, message
    finally:
        fresh.stop()
    slow = worker_module.Worker()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(worker_module, "STARTUP", 0.01)
        status, _, message = slow.solve(("up", "", "", "warm-up", 30, ""), 30)
    assert status is PlanStatus.TIMEOUT and "the planner process to start (0.01 s)" in message, message
    assert slow._process is None


# (a later search of the portfolio may time out still waiting for its new worker to start)
TIMEOUT_MESSAGE = re.compile(r"no plan within the 2 s timeout \(stopped after 2\.\d\d s(; [^)]+)?\)")


def test_the_timeout_bounds_ups_own_reading_and_grounding(tmp_path, warm_worker):
    # 3000 counters: UP needs seconds just to read and rewrite them, time its own timeout ignored
    kb = read(*write_pddl(tmp_path, ticks(3000)))
    planner = Planner(timeout=2)
    planner.profile = replace(planner.profile, searches=planner.profile.searches[:2])  # two show it
    start = time.perf_counter()
    result = planner.solve(kb)
    elapsed = time.perf_counter() - start
    assert result.status is PlanStatus.TIMEOUT
    tries = len(planner.profile.searches)  # each search of the portfolio gets the timeout
    assert 2 * tries <= elapsed, elapsed  # (and each killed worker's successor its start-up, apart)
    assert TIMEOUT_MESSAGE.fullmatch(result.message), result.message


@needs_proc
@pytest.mark.parametrize("backend", ["up", "warm"])
def test_a_timeout_kills_the_engine_and_the_next_call_plans(backend, tmp_path, warm_worker):
    """A deadline kills the engine: ENHSP's own java (up), or the worker hosting the JVM (warm).
    One complete search is enough to see it (each search's timeout: the test above; a pruned
    one may give up first)."""
    kb = read(*write_pddl(tmp_path, ticks(10)))
    planner = Planner(timeout=2, backend=backend)
    complete = [s for s in planner.profile.searches if s not in planner.profile.incomplete]
    planner.profile = replace(planner.profile, searches=tuple(complete[:1]))
    with EngineWatch(root=os.getpid(), mark=ENGINE_MARK[backend]) as watch:
        result = planner.solve(kb)
    assert result.status is PlanStatus.TIMEOUT and TIMEOUT_MESSAGE.fullmatch(result.message), result.message
    assert watch.seen, "the engine never ran: the test proved nothing"
    # a worker still starting when the deadline passed is kept (it has run nothing), idle
    worker = up_bridge._WORKER
    kept = {worker._process.pid} if worker._process is not None and not worker._ready else set()
    assert all_gone(watch.seen - kept, mark=ENGINE_MARK[backend]), f"the engine left running: {watch.seen}"
    counters = read_dir(FIXTURES[[p.name for p in FIXTURES].index("counters")])
    assert Planner(timeout=30, backend=backend).solve(counters).solved  # a fresh worker, started on demand


@needs_proc
@pytest.mark.parametrize("backend", ["up", "warm"])
def test_a_python_that_exits_mid_solve_leaves_no_engine(backend, tmp_path):
    paths = write_pddl(tmp_path, ticks(10))
    script = ("import threading, sys; from kb_agent.pddl import read; from kb_agent.planning import Planner; "
              f"kb = read({paths[0]!r}, {paths[1]!r}); "
              f"threading.Thread(target=Planner(timeout=60, backend={backend!r}).solve, args=(kb,), daemon=True).start(); "
              "sys.stdin.readline()")  # ends, planning, when the test says so
    # only the worker's atexit hook stops this java: the worker itself waits for UP's 60 s
    child = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdin=subprocess.PIPE, text=True)
    try:
        engines, end = set(), time.monotonic() + 20
        while not engines and time.monotonic() < end and child.poll() is None:
            time.sleep(0.05)
            engines = engines_below(child.pid, ENGINE_MARK[backend])
        assert engines, "the engine never started in the child"
        child.communicate("\n", timeout=20)
    finally:
        child.kill()
    assert child.returncode == 0
    assert all_gone(engines, mark=ENGINE_MARK[backend]), f"the engine left running after its Python exited: {engines}"


@needs_proc
def test_sigterm_mid_search_stops_the_engine_and_says_one_line(tmp_path):
    paths = write_pddl(tmp_path, ticks(10))
    child = subprocess.Popen([sys.executable, "-m", "kb_agent", "plan", *paths, "--timeout", "60"], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        engines, end = set(), time.monotonic() + 30
        while not engines and time.monotonic() < end and child.poll() is None:
            time.sleep(0.05)
            engines = engines_below(child.pid, ENGINE_MARK["warm"])
        assert engines, "the engine never started in the child"
        child.send_signal(signal.SIGTERM)
        out, err = child.communicate(timeout=20)
    finally:
        child.kill()
    assert child.returncode == 143 and err == "kb-agent: terminated\n", (child.returncode, err)
    assert all_gone(engines, within=0.5, mark=ENGINE_MARK["warm"]), f"the engine outlived its Python: {engines}"


def test_a_java_exception_in_the_engine_is_an_error_with_its_first_line(tmp_path):
    kb = read(*write_pddl(tmp_path, NEGATED_FORALL))
    result = Planner(timeout=30).solve(kb)
    assert result.status is PlanStatus.ERROR
    assert result.message == "enhsp failed: java.lang.RuntimeException: NNF with negated forall not supported yet"


def test_an_engine_syntax_error_prints_as_one_line(tmp_path, capsys):
    assert main(["plan", *write_pddl(tmp_path, START_ACTION)]) == 6
    out, err = capsys.readouterr()
    assert out == ""
    assert re.fullmatch(r"error: enhsp failed: line \d+:\d+ mismatched input 'start' expecting NAME\n", err), err


def _log(level: str, text: str) -> SimpleNamespace:
    """A stand-in for UP's LogMessage (stdout comes at INFO, stderr at ERROR level)."""
    return SimpleNamespace(level=SimpleNamespace(name=level), message=text)


def test_engine_failure_takes_the_exception_line_not_the_log_header():
    stdout = _log("INFO", "Domain parsed\nProblem parsed\nUnsolvable Problem\n")
    stderr = _log("ERROR", "Dec 15, 2026 8:19:20 PM planners.ENHSP main\nSEVERE: null\n"
                           'Exception in thread "main" java.lang.NullPointerException: Cannot read field "x"\n'
                           "\tat com.hstairs.ppmajal.problem.PDDLProblem.ground(PDDLProblem.java:1)\n")
    assert up_bridge.engine_failure([stdout, stderr], failed=False) == \
        'Exception in thread "main" java.lang.NullPointerException: Cannot read field "x"'
    assert up_bridge.engine_failure([stdout], failed=False) is None  # a plain "unsolvable" stays one


def test_an_unknown_engine_is_named_with_the_engines_there_are(pogostick_kb):
    result = Planner(engine="nope").solve(pogostick_kb)
    assert result.status is PlanStatus.UNAVAILABLE
    head, listed = result.message.split("; the engines it has: ")
    assert head == "no planning engine 'nope' in unified-planning"
    assert {"enhsp", "enhsp-opt", "enhsp-any"} <= set(listed.split(", "))
    assert "up_grounder" not in listed.split(", ")  # UP has it, but it does not plan


def test_the_exit_status_table():
    assert {s.value: code for s, code in EXIT_STATUS.items()} == {
        "solved": 0, "unsolvable": 1, "timeout": 3, "unavailable": 4, "unsupported": 5, "error": 6}


@pytest.mark.parametrize("command", ["plan", "check"])
@pytest.mark.parametrize("status", [s for s in PlanStatus if s is not PlanStatus.SOLVED])
def test_each_outcome_exits_with_its_status(command, status, monkeypatch, capsys):
    monkeypatch.setattr(up_bridge, "solve", lambda *a, **k: (status, [], "why"))
    assert main([command, str(POGOSTICK)]) == EXIT_STATUS[status]
    out, err = capsys.readouterr()
    # plan says how it ended on stderr (stdout is for the plan); check's report is its stdout
    line = (err if command == "plan" else out).splitlines()[-1]
    assert line.endswith(f"{status.value}: why") or line.startswith(f"{status.value}: why (")


@pytest.mark.parametrize("case, argv, timeout, code, line", [
    ("solved", [str(POGOSTICK)], "30", 0, r"plan length \d+, planning time .*"),
    ("unsolvable", CONTRADICTION, "30", 1, r"unsolvable: the planner found no plan: the goal cannot be reached"),
    ("relaxed", LOCKED, "30", 1, r"unsolvable: relaxed-unreachable: \(open\)"),
    # a loaded machine may stop it before the search, and says at which stage
    ("timeout", ticks(10), "1.5", 3, r"timeout: no plan within the 1\.5 s timeout \(stopped after 1\.\d\d s(; [a-z ]+)?\)"
                                          r"( \(\d searches, \d+\.\d\d s in all\))?"),
    ("unavailable", ["--engine", "nope", str(POGOSTICK)], "30", 4, r"unavailable: no planning engine 'nope' .*"),
    ("error", NEGATED_FORALL, "30", 6, r"error: enhsp failed: java\.lang\.RuntimeException: .*"),
])
def test_real_outcomes_exit_with_their_status(case, argv, timeout, code, line, tmp_path, capsys, warm_worker):
    args = write_pddl(tmp_path, argv) if isinstance(argv, tuple) else argv
    assert main(["plan", *args, "--timeout", timeout]) == code
    out, err = capsys.readouterr()
    assert re.fullmatch(line, err.splitlines()[-1])
    assert (out.splitlines()[-1].startswith("; cost = ") if code == 0 else out == "")


def test_plans_timeout_bounds_the_whole_command_not_each_search(tmp_path, capsys, warm_worker):
    """A problem no search solves: ``plan --timeout 2`` ends after about 2 s, not 2 s a search
    of the portfolio, and says so once."""
    start = time.perf_counter()
    assert main(["plan", *write_pddl(tmp_path, ticks(10)), "--timeout", "2"]) == 3
    elapsed = time.perf_counter() - start
    err = capsys.readouterr().err
    # (an incomplete search that gave up early is counted, once)
    assert re.fullmatch(r"timeout: no plan within the 2 s timeout \(stopped after 2\.\d\d s\)"
                        r"( \(\d searches, \d+\.\d\d s in all\))?\n", err), err
    assert elapsed < 2 * len(profile("enhsp").searches), elapsed  # the worker is started: what is left is 2 s


_WRITE = ("import sys; from kb_agent.planning import up_bridge; up_bridge._quiet_environment(); "
          "from unified_planning.io import PDDLReader, PDDLWriter; "
          "print(PDDLWriter(PDDLReader().parse_problem(sys.argv[1], sys.argv[2])).get_domain())")


def test_the_engine_gets_the_same_text_in_every_process(tmp_path):
    """UP keeps a domain's constants in sets, and ENHSP breaks ties by their order in the file
    it is given: the worker makes UP write them sorted, so a problem's plan does not depend on
    which process (hash seed, memory layout) answered."""
    _, domain, problem = up_bridge.write_temp(*_texts(read_dir(POGOSTICK)))
    texts = {subprocess.run([sys.executable, "-c", _WRITE, str(domain), str(problem)], capture_output=True,
                            text=True, check=True, cwd=ROOT, env={**os.environ, "PYTHONHASHSEED": seed}).stdout
             for seed in ("1", "2", "3")}
    assert len(texts) == 1
    [text] = texts
    names = text.split("(:constants")[1].split(" - ")[0].split()
    assert len(names) >= 5 and names == sorted(names)


def _texts(kb):
    from kb_agent.pddl import format_domain, format_problem
    return format_domain(kb), format_problem(kb)
