"""The console tables and text are printed to: the terminal's width, or unbounded on a pipe."""

from __future__ import annotations

import os
import sys

# the width a table may take where no terminal bounds it: a script reading the output gets each
# row as one line, however long
UNBOUNDED = 100_000


def console(**options):
    """A rich Console that fits where stdout goes: a terminal's width (``COLUMNS`` when set,
    also on a pipe), else no width at all, so a pipe or file gets no line split at 80 columns.
    A reader gone raises BrokenPipeError, for the command line to end quietly with 0 (rich
    itself would exit 1)."""
    from rich.console import Console

    class PipedConsole(Console):
        def on_broken_pipe(self) -> None:
            self.quiet = True  # nothing more to write
            raise BrokenPipeError

    columns = os.environ.get("COLUMNS", "")
    if getattr(sys.stdout, "isatty", lambda: False)() or columns.isdigit():
        return PipedConsole(**options)
    return PipedConsole(width=UNBOUNDED, soft_wrap=True, **options)
