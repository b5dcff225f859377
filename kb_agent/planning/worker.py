"""The planner's worker process: started on first use, one request at a time, on time.

A new worker gets :data:`STARTUP` s to be ready (its imports, and for a warm request its
JVM), once per process and apart from any request's timeout: counted against the first
search, the start made that search time out on a busy machine, and the kill that follows
made the next search start again. Then the caller waits for an answer until the request's
wall-clock deadline; when it passes, the worker is killed together with its engine processes (UP starts ENHSP's java in a session of its own,
so they are found by parentage, not by process group) and the next request starts a new
one. What the worker runs is :func:`kb_agent.planning.up_bridge._serve`; this module knows
processes, not planning.
"""

from __future__ import annotations

import atexit
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from multiprocessing.connection import Connection, Pipe
from pathlib import Path

from kb_agent.planning.result import PlanStatus

READY = "ready"  # the worker's first message: UP is imported and it takes requests
DIED = "the planner process died"  # how an answer begins when the worker ended mid-request
STARTUP = 120.0  # s a new worker may take to be ready, before a request's own timeout runs


class Worker:
    """The process that runs UP, one request at a time, for every Planner of this process.

    A plain ``python -c`` child, not a multiprocessing one: the "spawn" start method runs the
    caller's main script again in the child, which breaks any script without a main guard.
    """

    def __init__(self) -> None:
        self._process: subprocess.Popen | None = None
        self._conn: Connection | None = None
        self._scratch = ""  # the worker's temporary directory: a killed worker cleans nothing up
        self._ready = False
        self._lock = threading.Lock()
        self._at_exit = False

    def solve(self, request: tuple, timeout: float) -> tuple[PlanStatus, list, str]:
        """The worker's answer to ``request``, or TIMEOUT once ``timeout`` s of wall clock pass
        from when a ready worker has it (a worker that does not get ready within
        :data:`STARTUP` s is a TIMEOUT too, saying so)."""
        status, steps, message, start = self._locked_answer(request, timeout)
        if status is PlanStatus.TIMEOUT:
            message = _timeout_message(timeout, time.perf_counter() - start, message)
        return status, steps, message

    def prepare(self, kind: str) -> None:
        """Start a worker for requests of ``kind`` now, if none runs, without waiting for it to
        be ready: its start (imports, a JVM) overlaps the caller's own work."""
        with self._lock:
            if self._process is None or self._process.poll() is not None:
                self.stop()
                self._start(kind)

    def _locked_answer(self, request: tuple, timeout: float) -> tuple[PlanStatus, list, str, float]:
        """:meth:`_answer` for one caller at a time (the pipe carries one request at a time)."""
        start = time.perf_counter()
        if not self._lock.acquire(timeout=timeout):
            return PlanStatus.TIMEOUT, [], "another planner call", start
        try:
            return self._answer(request, timeout)
        except BaseException:  # an interrupt must not leave the engine running
            self.stop()
            raise
        finally:
            self._lock.release()

    def _answer(self, request: tuple, timeout: float) -> tuple[PlanStatus, list, str, float]:
        """Start the worker if need be (for requests of ``request``'s kind: its first item),
        send the request, wait ``timeout`` s for the answer; with the time the wait began."""
        if self._process is not None and self._process.poll() is not None:
            self.stop()  # it ended between requests (after an answer that left its JVM suspect)
        if self._process is None:
            self._start(request[0])
        start = time.perf_counter()
        try:
            if not self._ready:
                if not self._conn.poll(STARTUP):
                    self.stop()
                    return PlanStatus.TIMEOUT, [], f"the planner process to start ({STARTUP:g} s)", start
                self._conn.recv()  # READY
                self._ready = True
            start = time.perf_counter()
            self._conn.send(request)
            if not self._conn.poll(timeout):
                self.stop()
                self._start(request[0])  # the next request's worker starts while the caller goes on
                return PlanStatus.TIMEOUT, [], "", start
            return (*self._conn.recv(), start)
        except (EOFError, OSError):  # the worker died (a crash of UP itself, or killed from outside)
            return PlanStatus.ERROR, [], f"{DIED} (exit code {self.stop()})", start

    def _start(self, kind: str) -> None:
        """Start the worker in a session of its own, on one end of a socket pair, made ready
        for requests of ``kind``."""
        ours, theirs = Pipe()
        scratch = tempfile.mkdtemp(prefix="kb-agent-planner-")
        code = ("import json, sys; sys.path[:] = json.loads(sys.argv[1]); "  # find kb_agent as we do
                "from kb_agent.planning.up_bridge import _serve; _serve(int(sys.argv[2]), sys.argv[3], sys.argv[4])")
        try:
            self._process = subprocess.Popen(
                [sys.executable, "-c", code, json.dumps(sys.path), str(theirs.fileno()), scratch, str(kind)],
                pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL, start_new_session=True)
        finally:
            theirs.close()
        self._conn, self._scratch = ours, scratch
        if not self._at_exit:  # a Python that exits takes the worker and its engine with it
            atexit.register(self.stop)
            self._at_exit = True

    def stop(self) -> int | None:
        """Kill the worker and its engine processes now; the worker's exit status (None: none ran)."""
        if self._process is None:
            return None
        _kill_tree(self._process.pid)
        code = self._process.wait()  # a worker that had died already keeps its own status
        self._conn.close()
        shutil.rmtree(self._scratch, ignore_errors=True)
        self._process, self._conn, self._ready = None, None, False
        return code


def _timeout_message(timeout: float, elapsed: float, note: str) -> str:
    """The one wording of a timeout: the limit, the time it took to stop, and why if known."""
    because = f"; waiting for {note}" if note else ""
    return f"no plan within the {timeout:g} s timeout (stopped after {elapsed:.2f} s{because})"


def _kill_tree(pid: int) -> None:
    """SIGKILL a process and all its descendants; it is stopped first, so it starts no new one."""
    try:
        os.kill(pid, signal.SIGSTOP)
    except ProcessLookupError:
        return
    for victim in (pid, *_descendants(pid)):
        try:
            os.kill(victim, signal.SIGKILL)
        except ProcessLookupError:
            pass


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid``, from the process table of this moment."""
    children: dict[int, list[int]] = {}
    for child, parent in _parentage():
        children.setdefault(parent, []).append(child)
    found, todo = [], [pid]
    while todo:
        kids = children.get(todo.pop(), [])
        found += kids
        todo += kids
    return found


def _parentage() -> list[tuple[int, int]]:
    """(pid, parent pid) of every process: from /proc on Linux, from ``ps`` elsewhere."""
    if not os.path.isdir("/proc"):
        out = subprocess.run(["ps", "-A", "-o", "pid=", "-o", "ppid="], capture_output=True, text=True).stdout
        return [(int(a), int(b)) for a, b in (line.split() for line in out.splitlines())]
    pairs = []
    for entry in os.listdir("/proc"):
        try:
            stat = Path("/proc", entry, "stat").read_text() if entry.isdigit() else ""
        except OSError:  # the process ended meanwhile
            continue
        if stat:
            pairs.append((int(entry), int(stat.rsplit(")", 1)[1].split()[1])))
    return pairs
