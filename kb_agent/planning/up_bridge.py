"""The one place that calls unified-planning: PDDL text in, an engine's answer out, on time.

UP runs in one persistent worker process (:mod:`kb_agent.planning.worker`, started on first
use, importing UP once), so the timeout is a wall-clock limit on everything a call does: UP
reading and grounding the PDDL, the JVM starting, ENHSP searching. This module is what runs
in it: UP's reader and writer, the engine (started per call through UP, or ENHSP kept warm
in the worker's JVM, :mod:`kb_agent.planning.jvm`), and the engine's answer as a status.
"""

from __future__ import annotations

import io
import re
import tempfile
import warnings
from multiprocessing.connection import Connection
from pathlib import Path

from kb_agent.planning.engines import profile
from kb_agent.planning.result import PlanStatus
from kb_agent.planning.worker import DIED, READY, Worker

Answer = tuple[PlanStatus, list, str]  # (status, [(action name, (arg, ...)), ...], message)
_UNSOLVABLE = ("UNSOLVABLE_PROVEN", "UNSOLVABLE_INCOMPLETELY")
PRUNED = "found no plan (it prunes, so that proves nothing)"  # how an incomplete search's "no plan" ends
# lines by which a crashed JVM or engine announces itself (ENHSP logs some exceptions and exits 0)
_CRASH = re.compile(r"Exception in thread|java\.lang\.|\bError:|^[\w.$]+(Exception|Error)\b")


def solve(domain: str, problem: str, engine: str, timeout: float, search: str = "", warm: bool = False) -> Answer:
    """The engine's answer for PDDL text, within ``timeout`` s, by one of the engine's
    ``searches`` ("": its default); ``warm``: in the worker's JVM, not a JVM of its own.

    ENHSP ends its JVM (``System.exit``) on some inputs it cannot parse; a warm worker dies
    with it, and the request is asked again with a JVM of its own, whose output says why (with
    the timeout again: such an exit comes while reading, before any search)."""
    answer = _WORKER.solve(("warm" if warm else "up", domain, problem, engine, timeout, search), timeout)
    if warm and answer[0] is PlanStatus.ERROR and answer[2].startswith(DIED):
        return _WORKER.solve(("up", domain, problem, engine, timeout, search), timeout)
    return answer


def prepare(warm: bool = False) -> None:
    """Start the worker that :func:`solve` would use now, so that its start overlaps the
    caller's work (the first solve then waits only for what is left of it)."""
    _WORKER.prepare("warm" if warm else "up")


def _serve(fd: int, scratch: str, kind: str = "") -> None:
    """The worker's loop: UP imported once (and for ``kind`` "warm" the JVM started: part of
    the worker's start, not of a request's timeout), then one answer per request on the
    socket ``fd``.

    Its temporary files (ours and UP's) go to ``scratch``, which the caller removes when it
    stops the worker. After an answer that left the JVM suspect, the worker ends (the caller
    starts another for the next request).
    """
    from kb_agent.planning import jvm

    _die_with_parent()
    tempfile.tempdir = scratch
    conn = Connection(fd)
    _quiet_environment()
    if kind == "warm":
        jvm.start()
    conn.send(READY)
    while not jvm.broken():
        try:
            conn.send(_answer(conn.recv()))
        except (EOFError, OSError):  # the caller is gone
            return


def _die_with_parent() -> None:
    """Have Linux kill this worker when the process that started it ends, however it ends (a
    SIGKILL runs no atexit hook, and a worker deep in a search reads no end of its socket)."""
    import ctypes
    import signal
    import sys

    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass


def _answer(request: tuple) -> Answer:
    """The answer to one request; UP's own failure is an answer too (the worker lives on)."""
    kind, *args = request
    try:
        return (solve_warm_here if kind == "warm" else solve_here)(*args)
    except _Refused as refusal:
        return refusal.answer
    except Exception as err:
        return PlanStatus.ERROR, [], _one_line(f"unified-planning failed: {type(err).__name__}: {err}")


def _quiet_environment():
    """UP's environment with the PDDL reader loaded and the per-call credits switched off."""
    import unified_planning.io  # noqa: F401 - loaded once here, not in the first request
    from unified_planning.shortcuts import get_environment

    _constants_in_order()
    _domains_parsed_once()
    env = get_environment()
    env.credits_stream = None  # engines print credits on every call otherwise
    env.error_used_name = False
    return env


def solve_here(domain: str, problem: str, engine: str, timeout: float, search: str = "") -> Answer:
    """What :func:`solve` returns, computed in this process by UP's engine (a process per call)."""
    import unified_planning.exceptions as up_errors
    from unified_planning.shortcuts import OneshotPlanner

    env = _quiet_environment()
    _check_engine(env, engine)
    tmp, domain_path, problem_path = write_temp(domain, problem)
    with tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # UP warns about reused names; the outcome says it all
        up_problem = _read(env, domain_path, problem_path)
        try:
            params = {"params": search} if search else {}
            with OneshotPlanner(name=engine, problem_kind=up_problem.kind, params=params) as planner:
                # the caller enforces the limit; the engine's own timeout only covers a vanished caller.
                # With a stream UP reads the output as it comes and waits for the engine to end.
                result = planner.solve(up_problem, timeout=timeout, output_stream=io.StringIO())
        except (up_errors.UPUnsupportedProblemTypeError, up_errors.UPProblemDefinitionError) as err:
            return PlanStatus.UNSUPPORTED, [], _one_line(f"engine {engine!r} cannot handle this problem: {err}")
        except FileNotFoundError as err:  # java itself missing at call time
            return PlanStatus.UNAVAILABLE, [], f"planner could not start: {err}"
    return _believed(_outcome(result, engine), engine, search)


def solve_warm_here(domain: str, problem: str, engine: str, timeout: float, search: str = "") -> Answer:
    """What :func:`solve_here` returns, with the engine's command run in this process's JVM
    (:mod:`kb_agent.planning.jvm`). The engine reads kb-agent's own PDDL text, the text
    kb-agent's reader reads back, not UP's rewriting of it: UP's reading and writing took
    longer than ENHSP's search on a run's problems (docs/planner.md). The command is the one
    UP would run; an engine whose command is not ``java -jar`` runs as UP runs it."""
    from unified_planning.engines import LogLevel, LogMessage

    from kb_agent.planning import jvm

    env = _quiet_environment()
    _check_engine(env, engine)
    up_engine = env.factory.engine(engine)(params=search or None)
    tmp, domain_path, problem_path = write_temp(domain, problem)
    with tmp:
        plan_path = Path(tmp.name) / "plan.txt"
        command = up_engine._get_cmd(str(domain_path), str(problem_path), str(plan_path))
        if command[:2] != ["java", "-jar"]:
            return solve_here(domain, problem, engine, timeout, search)
        ran = jvm.run_main(command[2], command[3:])
        steps = _plan_steps(plan_path.read_text()) if plan_path.is_file() else None
    logs = [LogMessage(LogLevel.INFO, ran.out), LogMessage(LogLevel.ERROR, "\n".join(filter(None, (ran.thrown, ran.err))))]
    failure = engine_failure(logs, failed=bool(ran.thrown))
    if failure:
        return PlanStatus.ERROR, [], f"{engine} failed: {failure}"
    if steps is not None:
        return PlanStatus.SOLVED, steps, ""
    return _believed((PlanStatus.UNSOLVABLE, [], "the planner found no plan: the goal cannot be reached"),
                     engine, search)


def _plan_steps(text: str) -> list[tuple[str, tuple[str, ...]]]:
    """The steps of a plan file as ENHSP writes it: one ``(action arg ...)`` a line."""
    steps = []
    for line in text.splitlines():
        line = line.split(";", 1)[0].strip()
        if line.startswith("(") and line.endswith(")"):
            name, *args = line[1:-1].split()
            steps.append((name, tuple(args)))
    return steps


class _Refused(Exception):
    """A request answered before any engine runs (``answer`` says why)."""

    def __init__(self, status: PlanStatus, message: str):
        super().__init__(message)
        self.answer: Answer = (status, [], message)


def _check_engine(env, engine: str) -> None:
    """Refused as UNAVAILABLE where UP has no one-shot planner of that name."""
    planners = [n for n in env.factory.engines if env.factory.engine(n).is_oneshot_planner()]
    if engine not in planners:
        raise _Refused(PlanStatus.UNAVAILABLE, f"no planning engine {engine!r} in unified-planning; "
                                               f"the engines it has: {', '.join(planners)}")


def _read(env, domain_path: Path, problem_path: Path):
    """UP's problem from the files; refused as UNSUPPORTED where UP cannot read them."""
    from unified_planning.io import PDDLReader

    try:
        return PDDLReader(env).parse_problem(str(domain_path), str(problem_path))
    except Exception as err:  # UP's reader raises many kinds; all mean "UP cannot read this"
        raise _Refused(PlanStatus.UNSUPPORTED, _one_line(f"unified-planning cannot read the PDDL: {err}")) from None


def _believed(answer: Answer, engine: str, search: str) -> Answer:
    """The answer, where an incomplete search's "no plan" (it prunes) is only a timeout."""
    if answer[0] is PlanStatus.UNSOLVABLE and search in profile(engine).incomplete:
        return PlanStatus.TIMEOUT, [], f"{search} {PRUNED}"
    return answer


def _outcome(result, engine: str) -> tuple[PlanStatus, list, str]:
    """UP's result as a status, believing a crash in the engine's output over UP's verdict."""
    status = result.status.name
    if result.plan is not None and status.startswith("SOLVED"):
        steps = [(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in result.plan.actions]
        return PlanStatus.SOLVED, steps, ""
    failure = engine_failure(result.log_messages or [], failed=status not in (*_UNSOLVABLE, "TIMEOUT"))
    if failure:
        return PlanStatus.ERROR, [], f"{engine} failed: {failure}"
    if status in _UNSOLVABLE:
        return PlanStatus.UNSOLVABLE, [], "the planner found no plan: the goal cannot be reached"
    if status == "TIMEOUT":
        return PlanStatus.TIMEOUT, [], ""
    return PlanStatus.ERROR, [], f"{engine} ended with {status}"


def engine_failure(logs: list, failed: bool) -> str | None:
    """The engine's first line saying what went wrong, or None when its output shows no crash.

    ``logs`` are UP's log messages of the run (stdout at INFO, stderr at ERROR level); stderr is
    read first. When UP already knows the run ``failed`` (a non-zero exit), the first non-empty
    line is the reason even if it has no crash marker (ENHSP's syntax errors have none).
    """
    ordered = sorted(logs, key=lambda log: log.level.name != "ERROR")  # stable: stderr, then stdout
    lines = [line.strip() for log in ordered for line in str(log.message).splitlines() if line.strip()]
    crash = next((line for line in lines if _CRASH.search(line)), None)
    return _one_line(crash or (lines[0] if failed and lines else "")) or None


def _one_line(text: str) -> str:
    """``text`` with every run of whitespace, newlines included, as one space."""
    return " ".join(text.split())


def write_temp(domain: str, problem: str) -> tuple[tempfile.TemporaryDirectory, Path, Path]:
    """The PDDL text as files in a fresh temporary directory (UP's reader reads files)."""
    tmp = tempfile.TemporaryDirectory(prefix="kb-agent-")
    d, p = Path(tmp.name) / "domain.pddl", Path(tmp.name) / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return tmp, d, p


_WORKER = Worker()


def _constants_in_order() -> None:
    """Make UP write a domain's constants sorted by name.

    UP's PDDL writer (which hands the engine its files) keeps the constants of each type in a
    set, so their order in the file changes from process to process (the objects hash by
    their type as well as their name), and ENHSP, breaking ties by that order, finds
    different plans for the same problem: a run's plans depended on which worker process
    answered. Sorted, the same PDDL text gives the same plan in every process.
    """
    from unified_planning.io.pddl_writer import PDDLWriter

    if getattr(PDDLWriter, "_kb_agent_sorted", False):
        return
    populate = PDDLWriter._populate_domain_objects

    def populate_sorted(self, extractor) -> None:
        populate(self, extractor)
        self.domain_objects = {t: _ByName(objects) for t, objects in self.domain_objects.items()}

    PDDLWriter._populate_domain_objects = populate_sorted
    PDDLWriter._kb_agent_sorted = True


def _domains_parsed_once() -> None:
    """Make UP's PDDL reader parse each domain text once per worker.

    A run asks for plans of one domain from many states: the problem text changes with every
    call, the domain's far less often, and parsing it (pyparsing, the bulk of UP's reading)
    took most of a warm call. The grammar's parse result is read, not changed, by the reader,
    so the last few domains' results are kept by text and handed out again.
    """
    from unified_planning.io import pddl_reader

    if getattr(pddl_reader, "_kb_agent_memo", False):
        return
    parse, memo = pddl_reader.parse_string, {}

    def parse_memo(grammar, text, parse_all):
        key = (id(grammar), text, parse_all)
        if key not in memo:
            if len(memo) >= _PARSED_KEPT:
                memo.pop(next(iter(memo)))
            memo[key] = parse(grammar, text, parse_all)
        return memo[key]

    pddl_reader.parse_string = parse_memo
    pddl_reader._kb_agent_memo = True


_PARSED_KEPT = 8  # domain and problem parse results kept (a problem text rarely comes twice)


class _ByName(set):
    """A set of UP objects that iterates in name order (see :func:`_constants_in_order`)."""

    def __iter__(self):
        return iter(sorted(set.__iter__(self), key=lambda o: o.name))
