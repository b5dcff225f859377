"""The problems a run asks the engine, kept as files: a corpus to measure searches on.

With :data:`RECORD_VARIABLE` naming a directory, every PDDL text the planner hands the
engine is written there once per distinct (domain, problem) pair, as
``DIR/<first 16 hex digits of sha256(domain + problem)>/domain.pddl`` and ``problem.pddl``:
the folder layout ``kb-agent bench searches DIR`` reads. The texts are the engine's, so a
search run on them sees what the run's search saw. Recording never stops planning: a
directory that cannot be written is one warning, and nothing more is recorded there.
"""

from __future__ import annotations

import hashlib
import os
import warnings
from pathlib import Path

RECORD_VARIABLE = "KB_AGENT_RECORD_PROBLEMS"


class ProblemRecorder:
    """Writes each (domain, problem) pair it is given once under ``directory``."""

    def __init__(self, directory: Path):
        self.directory = directory
        self.failed = False  # the directory could not be written: recording stopped

    @classmethod
    def from_environment(cls) -> ProblemRecorder | None:
        """A recorder into $KB_AGENT_RECORD_PROBLEMS, or None when it is unset or empty."""
        directory = os.environ.get(RECORD_VARIABLE, "").strip()
        return cls(Path(directory)) if directory else None

    def record(self, domain: str, problem: str) -> None:
        """Keep the pair unless it is kept already (by this or another process: the problem
        file is written last, each file by a rename, so a folder that has it is complete)."""
        if self.failed:
            return
        folder = self.directory / hashlib.sha256((domain + problem).encode()).hexdigest()[:16]
        if (folder / "problem.pddl").is_file():
            return
        try:
            folder.mkdir(parents=True, exist_ok=True)
            for name, text in (("domain.pddl", domain), ("problem.pddl", problem)):
                partial = folder / f"{name}.{os.getpid()}.tmp"
                partial.write_text(text)
                partial.replace(folder / name)
        except OSError as err:
            self.failed = True
            warnings.warn(f"{RECORD_VARIABLE}: cannot record planning problems in {self.directory} "
                          f"({err.strerror or err}); planning goes on without recording", stacklevel=2)
