"""What the agent says as it goes: plans, failures, diagnoses, learning progress, write-backs.

:class:`Reporter` prints with rich (a progress bar while learning); :class:`QuietReporter`
keeps the same events in a list, for tests and batch runs.
"""

from __future__ import annotations

from typing import Any


class QuietReporter:
    """Collects events without printing."""

    def __init__(self) -> None:
        self.events: list[tuple[str, Any]] = []

    def emit(self, kind: str, payload: Any) -> None:
        if kind != "progress":  # a heartbeat of wall time, not an event of the run
            self.events.append((kind, payload))

    def learning(self, label: str, total_steps: int):
        """A progress callback for a learner (returns True: go on)."""
        def callback(progress) -> bool:
            return True
        return callback

    def close_learning(self) -> None:
        pass


class _Repeats:
    """The plan said last, and how often the very same came again since, with nothing said in
    between: an evaluation plans the same a hundred times, said once and counted."""

    def __init__(self) -> None:
        self._last: tuple | None = None
        self._count = 0

    def again(self, kind: str, payload: Any) -> bool:
        """Whether this event is the plan said last once more (then counted, not to be said)."""
        plan = tuple(payload.plan) if kind == "plan" else None
        if plan is not None and plan == self._last:
            self._count += 1
            return True
        self._last = plan
        return False

    def said(self) -> str | None:
        """The line for the repeats counted since the plan was said, once (None: there were none)."""
        count, self._count = self._count, 0
        return f"the same plan {count} more time{'s' * (count > 1)}" if count else None


class Reporter(QuietReporter):
    """Prints each event as it happens, with a progress bar while a learner runs; not
    ``verbose``, only warnings (on stderr). A plan is one line, cut to the terminal's width
    (its first steps and its last), unless ``full_plans``; the run directory keeps them all."""

    def __init__(self, verbose: bool = True, full_plans: bool = False) -> None:
        super().__init__()
        from rich.console import Console

        from kb_agent.terminal import console

        self.console = console(highlight=False)  # the terminal's width; on a pipe, lines unsplit
        self.errors = Console(highlight=False, stderr=True)
        self.verbose, self.full_plans = verbose, full_plans
        self._progress = None
        self._plans = _Repeats()

    def emit(self, kind: str, payload: Any) -> None:
        super().emit(kind, payload)
        if kind == "warning" and not self.verbose:
            self.errors.print(f"[yellow]{kind}[/] {payload}")
        if not self.verbose or (kind == "progress" and not self.console.is_terminal):
            return
        if self._plans.again(kind, payload):
            return
        if again := self._plans.said():
            self.console.print(f"[dim]  {again}[/]")
        if kind == "plan":
            head = f"plan {len(payload.plan)} steps{' (cached)' if payload.cached else ''}: "
            steps = [str(s) for s in payload.plan]
            line = " ".join(steps) if self.full_plans else fit(steps, self.console.width - len(head))
            self.console.print(f"[bold]{head[:4]}[/]{head[4:]}{line}", soft_wrap=self.full_plans)
        elif kind == "diagnosis":
            self.console.print(f"[bold red]diagnosis[/]\n{payload}")
        elif kind == "learned":
            self.console.print(f"[bold green]written back[/]\n{payload}")
        elif kind in ("event", "warning"):
            self.console.print(f"[yellow]{kind}[/] {payload}")
        elif kind == "message":
            self.console.print(payload)
        elif kind == "progress":
            self.console.print(f"[dim]{payload}[/]")

    def learning(self, label: str, total_steps: int):
        if not self.verbose:
            return super().learning(label, total_steps)
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self._progress = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                                  TextColumn("{task.completed:>7.0f}/{task.total:.0f} steps"),
                                  TextColumn("success {task.fields[rate]:.2f}  eps {task.fields[eps]:.2f}"),
                                  TimeElapsedColumn(), console=self.console, transient=False)
        task = self._progress.add_task(f"learning {label}", total=total_steps, rate=0.0, eps=1.0)
        self._progress.start()

        def callback(progress) -> bool:
            self._progress.update(task, completed=progress.steps, rate=progress.success_rate, eps=progress.epsilon)
            return True
        return callback

    def close_learning(self) -> None:
        if self._progress is not None:
            self._progress.stop()
            self._progress = None


class Logged(QuietReporter):
    """Another reporter's events, each also written whole to a log file as it comes (plans in
    full, a multi-line payload indented under its line, the seconds since the log was opened in
    front): what a run printed, or did not print under ``--quiet``, kept beside its results.
    The file is appended to (a resumed run goes on in it) and flushed line by line, so a crash
    loses none of it. The same plan again is counted, as on the terminal (an evaluation plans
    the same a hundred times); the progress heartbeats are left out: the times say as much."""

    def __init__(self, inner: QuietReporter, path, heading: str) -> None:
        import threading
        import time

        super().__init__()
        self.inner, self.events = inner, inner.events  # one list of events, the inner reporter's
        self._clock, self._start, self._lock = time.perf_counter, time.perf_counter(), threading.Lock()
        self._file = open(path, "a", encoding="utf-8")  # noqa: SIM115 (open for the run's life: close())
        self._plans = _Repeats()
        self._write(heading)

    def emit(self, kind: str, payload: Any) -> None:
        self.inner.emit(kind, payload)
        if kind == "progress":
            return
        with self._lock:
            if self._plans.again(kind, payload):
                return
            if again := self._plans.said():
                self._write(again)
            if kind == "plan":
                self._write(f"plan {len(payload.plan)} steps{' (cached)' if payload.cached else ''}: "
                            + " ".join(str(s) for s in payload.plan))
            else:
                self._write(str(payload).strip("\n") if kind == "message" else f"{kind} {payload}")

    def _write(self, text: str) -> None:
        head, *rest = text.split("\n")
        stamp = f"{self._clock() - self._start:8.1f} s  "
        self._file.write(stamp + head + "".join(f"\n{' ' * len(stamp)}{line}" for line in rest) + "\n")
        self._file.flush()

    def learning(self, label: str, total_steps: int):
        return self.inner.learning(label, total_steps)

    def close_learning(self) -> None:
        self.inner.close_learning()

    def close(self) -> None:
        with self._lock:
            if again := self._plans.said():
                self._write(again)
            self._file.close()


def fit(steps: list[str], width: int) -> str:
    """The steps joined by spaces within ``width`` characters: all of them if they fit, else
    the first ones, how many are left out, and the last one."""
    line = " ".join(steps)
    if len(line) <= width or len(steps) < 3:
        return line
    last, shown = steps[-1], []
    gap = lambda: f"… {len(steps) - 1 - len(shown)} more …"  # noqa: E731
    for step in steps[:-1]:
        shown.append(step)
        if len(" ".join([*shown, gap(), last])) > width:
            shown.pop()
            break
    return " ".join([*shown, gap(), last])
