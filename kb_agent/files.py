"""Files read and written with errors a user can act on, and writes a kill cannot tear.

Reading: a missing file, a folder, unreadable or non-UTF-8 text each becomes one
:class:`~kb_agent.errors.SourceError` naming the file. Writing: whole files are written to a
temporary file and renamed into place; records are appended as whole lines, and a reader
drops a torn last line (a kill during an append) instead of failing on it.
"""

from __future__ import annotations

import gzip
import json
import os
from pathlib import Path
from typing import Any

from kb_agent.errors import KBAgentError, SourceError


def read_text(path: str | Path) -> str:
    """A text file's content as UTF-8, or a SourceError naming the file and the problem."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SourceError("file not found", file=str(path)) from None
    except IsADirectoryError:
        raise SourceError("is a folder, expected a file", file=str(path)) from None
    except UnicodeDecodeError as err:
        line = err.object[:err.start].count(b"\n") + 1
        raise SourceError(f"not UTF-8 text (byte {err.object[err.start]:#04x})", file=str(path), line=line) from None
    except OSError as err:
        raise SourceError(f"cannot read it: {err.strerror or err}", file=str(path)) from None


def read_json(path: str | Path) -> Any:
    """A JSON file's content, or a SourceError naming the file, line and column."""
    text = read_text(path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise SourceError(f"not valid JSON: {err.msg}", file=str(path), line=err.lineno, column=err.colno) from None


# how far a compressed file may expand: a transition log is tens of MiB after a long run,
# while a 1 MB file can expand to 1 GiB (the reader's memory, 2.3 GB of it when it did)
MAX_EXPANDED = 256 * 2**20


def read_gzip(path: str | Path, limit: int | None = None) -> bytearray:
    """A gzip file's content, read in chunks and refused past ``limit`` bytes expanded (default
    :data:`MAX_EXPANDED`) with a SourceError naming the file."""
    limit = MAX_EXPANDED if limit is None else limit
    data = bytearray()
    with gzip.open(path, "rb") as f:
        while chunk := f.read(2**20):
            data += chunk
            if len(data) > limit:
                raise SourceError(f"expands to more than {limit / 2**20:g} MiB; refused as not a file kb-agent "
                                  "wrote", file=str(path))
    return data


def inside(folder: str | Path, name: str, file: str | None = None) -> Path:
    """``folder / name`` where ``name`` (a path a file in ``folder`` gives, such as an executor's
    checkpoint) is relative and stays in ``folder``, symbolic links followed; else a
    SourceError naming ``file`` (the file that gave it) and the path."""
    folder = Path(folder)
    path = folder / name
    if Path(name).is_absolute() or not path.resolve().is_relative_to(folder.resolve()):
        raise SourceError(f"{name!r} is outside {folder}: a path a domain folder names must stay in it",
                          file=file or str(folder))
    return path


def write_text(path: str | Path, text: str) -> None:
    """Write a whole file atomically: it is there complete or not at all."""
    path = Path(path)
    partial = path.with_name(path.name + ".partial")
    try:
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, path)
    except OSError as err:
        partial.unlink(missing_ok=True)
        raise KBAgentError(f"{path}: cannot write it: {err.strerror or err}") from None


def append_record(path: str | Path, record: dict) -> None:
    """Append one JSON record as a line; a torn line a kill left behind is dropped first."""
    path = Path(path)
    lines = [json.dumps(r) for r in read_records(path)] if path.exists() else []
    write_text(path, "".join(line + "\n" for line in [*lines, json.dumps(record)]))


def read_records(path: str | Path) -> list[dict]:
    """The JSON records of a file of lines; a torn last line (no newline, or not JSON) is
    dropped: it is the one record a kill interrupted."""
    text = read_text(path)
    lines = text.split("\n")
    records = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError as err:
            if number == len(lines):  # the last line, without its newline: torn by a kill
                break
            raise SourceError(f"not a JSON record: {err.msg}", file=str(path), line=number, column=err.colno) from None
    return records
