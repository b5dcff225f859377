"""Placeholder slots: reserved places for entities, actions and goals that novelties bring.

A fixed-size network cannot grow an input when a novelty adds an entity, nor an output when
it adds an action. So the KB reserves a fixed number of slots of each kind up front; the
diagnosis fills them as unknown things appear, and every network keeps its shape, which is
what makes transfer between executors possible.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kb_agent.errors import KBAgentError
from kb_agent.kb.elements import Provenance

SLOT_KINDS = ("entity", "action", "goal")


class SlotsFull(KBAgentError):
    """No free placeholder slot of the asked kind is left."""


@dataclass(frozen=True)
class Slot:
    kind: str
    index: int
    name: str
    provenance: Provenance


@dataclass
class PlaceholderSlots:
    """Capacities per kind and the slots filled so far, in filling order."""

    capacity: dict[str, int] = field(default_factory=lambda: {k: 0 for k in SLOT_KINDS})
    filled: list[Slot] = field(default_factory=list)

    def __post_init__(self) -> None:
        unknown = set(self.capacity) - set(SLOT_KINDS)
        if unknown:
            raise KBAgentError(f"unknown placeholder kind(s) {sorted(unknown)}; expected {SLOT_KINDS}")
        if any(n < 0 for n in self.capacity.values()):
            raise KBAgentError(f"placeholder capacities must be >= 0, got {self.capacity}")
        self.capacity = {k: int(self.capacity.get(k, 0)) for k in SLOT_KINDS}

    def of_kind(self, kind: str) -> list[Slot]:
        return [s for s in self.filled if s.kind == kind]

    def free(self, kind: str) -> int:
        return self.capacity[kind] - len(self.of_kind(kind))

    def index_of(self, kind: str, name: str) -> int | None:
        return next((s.index for s in self.of_kind(kind) if s.name == name), None)

    def fill(self, kind: str, name: str, provenance: Provenance | str) -> Slot:
        """Give ``name`` the next free slot of ``kind`` (idempotent for a name already there)."""
        if kind not in SLOT_KINDS:
            raise KBAgentError(f"unknown placeholder kind {kind!r}; expected one of {SLOT_KINDS}")
        existing = self.index_of(kind, name)
        if existing is not None:
            return self.of_kind(kind)[existing]
        if self.free(kind) <= 0:
            raise SlotsFull(f"all {self.capacity[kind]} {kind} placeholder slots are taken "
                            f"({', '.join(s.name for s in self.of_kind(kind))}); cannot place {name!r}. "
                            f"Reserve more in the domain folder's agent.yaml (placeholders: {kind}s: N)")
        slot = Slot(kind, len(self.of_kind(kind)), name, Provenance.parse(provenance))
        self.filled.append(slot)
        return slot

    def reserve(self, **capacity: int) -> None:
        """Set how many slots of each kind there are (``entity=12, action=24``)."""
        unknown = set(capacity) - set(SLOT_KINDS)
        if unknown or any(int(n) != n or n < len(self.of_kind(k)) for k, n in capacity.items() if k in SLOT_KINDS):
            raise KBAgentError(f"placeholder capacities must be kinds of {SLOT_KINDS} with at least the "
                               f"slots already filled, got {capacity}")
        self.capacity.update({k: int(n) for k, n in capacity.items()})

    def copy(self) -> PlaceholderSlots:
        return PlaceholderSlots(dict(self.capacity), list(self.filled))
