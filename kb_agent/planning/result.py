"""What a planner call returns: a typed status and the plan in the KB's own names."""

from __future__ import annotations

import enum
from dataclasses import dataclass


class PlanStatus(str, enum.Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    UNAVAILABLE = "unavailable"  # engine or Java missing
    UNSUPPORTED = "unsupported"  # the engine cannot handle this kind of problem
    ERROR = "error"


# The exit status of `kb-agent plan` and `kb-agent check` for each planner outcome, one each, so
# a script can tell a proven "no plan" from running out of time. 2 is not here: it stays the
# whole CLI's "bad input" (a file that does not parse, a bad option).
EXIT_STATUS: dict[PlanStatus, int] = {
    PlanStatus.SOLVED: 0,
    PlanStatus.UNSOLVABLE: 1,
    PlanStatus.TIMEOUT: 3,
    PlanStatus.UNAVAILABLE: 4,
    PlanStatus.UNSUPPORTED: 5,
    PlanStatus.ERROR: 6,
}


@dataclass(frozen=True)
class PlanStep:
    """One grounded operator of a plan, in the KB's own names."""

    operator: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.operator, *self.args)) + ")"


@dataclass(frozen=True)
class PlanResult:
    status: PlanStatus
    plan: tuple[PlanStep, ...] = ()
    engine: str = ""
    seconds: float = 0.0
    message: str = ""
    cached: bool = False
    warnings: tuple[str, ...] = ()  # one line each: what was changed to plan at all, and why

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED

    def as_pairs(self) -> list[tuple[str, tuple[str, ...]]]:
        return [(s.operator, s.args) for s in self.plan]
