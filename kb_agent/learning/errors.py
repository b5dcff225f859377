"""Errors of the learners a user can act on (a bad setting, checkpoint or set of weights)."""

from __future__ import annotations

from kb_agent.errors import KBAgentError


class LearnerConfigError(KBAgentError):
    """A learner setting out of range, unknown, or inconsistent with the env."""


class TransferError(KBAgentError):
    """Weights that do not fit a learner's network (another architecture or slot layout)."""


class CheckpointError(KBAgentError):
    """A checkpoint file that cannot be read or does not fit the learner asked for."""

    def __init__(self, path: object, problem: str | None = None):
        # One argument is a whole message (re-raising another CheckpointError's text).
        self.path, self.problem = str(path), problem
        super().__init__(f"{self.path}: {problem}" if problem is not None else self.path)
