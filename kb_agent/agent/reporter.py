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


class Reporter(QuietReporter):
    """Prints each event as it happens, with a progress bar while a learner runs; not
    ``verbose``, only warnings (on stderr)."""

    def __init__(self, verbose: bool = True) -> None:
        super().__init__()
        from rich.console import Console

        self.console = Console(highlight=False)
        self.errors = Console(highlight=False, stderr=True)
        self.verbose = verbose
        self._progress = None

    def emit(self, kind: str, payload: Any) -> None:
        super().emit(kind, payload)
        if kind == "warning":
            (self.console if self.verbose else self.errors).print(f"[yellow]{kind}[/] {payload}")
        elif not self.verbose:
            return
        elif kind == "plan":
            steps = " ".join(str(s) for s in payload.plan)
            cached = " (cached)" if payload.cached else ""
            self.console.print(f"[bold]plan[/] {len(payload.plan)} steps{cached}: {steps}")
        elif kind == "diagnosis":
            self.console.print(f"[bold red]diagnosis[/]\n{payload}")
        elif kind == "learned":
            self.console.print(f"[bold green]written back[/]\n{payload}")
        elif kind == "event":
            self.console.print(f"[yellow]{kind}[/] {payload}")
        elif kind == "message":
            self.console.print(payload)
        elif kind == "progress" and self.console.is_terminal:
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
