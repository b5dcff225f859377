"""Errors a user can act on. The CLI prints them as one line and exits with status 2."""

from __future__ import annotations


class KBAgentError(Exception):
    """Base of every error caused by bad input (a file, a name, a setting), not by a bug."""


class SourceError(KBAgentError):
    """Bad content in a file: names the file, the place in it, and what was expected."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 column: int | None = None, field: str | None = None):
        self.message, self.file, self.line, self.column, self.field = message, file, line, column, field
        super().__init__(self.describe())

    def describe(self) -> str:
        where = self.file or "<string>"
        if self.line is not None:
            where += f":{self.line}" + (f":{self.column}" if self.column is not None else "")
        if self.field:
            where += f" [{self.field}]"
        return f"{where}: {self.message}"
