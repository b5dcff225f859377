"""The planner's seam: a backend turns PDDL text into an engine's answer within a deadline.

Two backends, both in the planner's worker process (:mod:`kb_agent.planning.worker`), so a
deadline kills whatever runs and the next call starts afresh:

- ``up``: UP's own engine call, a process per solve (any one-shot planner UP has);
- ``warm``: the same UP reading and writing, the engine's command run in a JVM the worker
  keeps (:mod:`kb_agent.planning.jvm`), for engines whose profile allows it.

``backend_for`` picks the warm one where the engine's profile allows it and JPype can start
a JVM, else ``up``. A unit test of the planner passes a backend of its own.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Protocol

from kb_agent.planning import up_bridge
from kb_agent.planning.engines import profile
from kb_agent.planning.result import PlanStatus

Answer = tuple[PlanStatus, list, str]  # (status, [(action name, (arg, ...)), ...], message)


class PlanningBackend(Protocol):
    """Solves PDDL text with a UP engine by one of its searches within ``timeout`` s of wall clock."""

    name: str

    def solve(self, domain: str, problem: str, engine: str, timeout: float, search: str = "") -> Answer: ...

    def prepare(self) -> None:
        """Get ready to solve (start a process, a JVM) without waiting: a caller that will plan
        soon says so, and the start overlaps its own work. It may do nothing."""


@dataclass(frozen=True)
class WorkerBackend:
    """A backend in the worker process: ``warm`` keeps the engine's JVM up between solves."""

    name: str
    warm: bool = False

    def solve(self, domain: str, problem: str, engine: str, timeout: float, search: str = "") -> Answer:
        return up_bridge.solve(domain, problem, engine, timeout, search, warm=self.warm)

    def prepare(self) -> None:
        up_bridge.prepare(warm=self.warm)


BACKENDS: dict[str, PlanningBackend] = {"up": WorkerBackend("up"), "warm": WorkerBackend("warm", warm=True)}


BACKEND_VARIABLE = "KB_AGENT_PLANNER_BACKEND"  # a backend name, for every planner that names none


def backend_for(engine: str, name: str | None = None) -> PlanningBackend:
    """The backend ``name`` (None: $KB_AGENT_PLANNER_BACKEND if set, else warm where
    ``engine``'s profile allows it and JPype runs here)."""
    name = name or os.environ.get(BACKEND_VARIABLE) or None
    if name is not None:
        if name not in BACKENDS:
            raise ValueError(f"no planner backend {name!r}; the backends: {', '.join(BACKENDS)}")
        return BACKENDS[name]
    from kb_agent.planning import jvm

    return BACKENDS["warm" if profile(engine).warm and jvm.available() is None else "up"]
