"""What changed between two KnowledgeBases, as data and as readable text."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from kb_agent.kb.base import KnowledgeBase

CATEGORIES = ("types", "entities", "predicates", "fluents", "operators", "actions")


@dataclass
class KBDiff:
    """Names added, changed and removed per category, plus slot fills and task changes."""

    added: dict[str, list[str]] = field(default_factory=dict)
    changed: dict[str, list[str]] = field(default_factory=dict)
    removed: dict[str, list[str]] = field(default_factory=dict)
    slots_filled: list[str] = field(default_factory=list)
    task_changed: bool = False

    def __bool__(self) -> bool:
        return bool(self.added or self.changed or self.removed or self.slots_filled or self.task_changed)

    def as_dict(self) -> dict:
        return {"added": self.added, "changed": self.changed, "removed": self.removed,
                "slots_filled": self.slots_filled, "task_changed": self.task_changed}

    def __str__(self) -> str:
        if not self:
            return "no change"
        lines = []
        for sign, table in (("+", self.added), ("~", self.changed), ("-", self.removed)):
            for category, names in table.items():
                lines.append(f"{sign} {category}: {', '.join(names)}")
        if self.slots_filled:
            lines.append(f"+ placeholder slots: {', '.join(self.slots_filled)}")
        if self.task_changed:
            lines.append("~ task (initial state or goal)")
        return "\n".join(lines)


def diff(before: KnowledgeBase, after: KnowledgeBase) -> KBDiff:
    result = KBDiff()
    for category in CATEGORIES:
        old, new = getattr(before, category), getattr(after, category)
        for table, names in ((result.added, [n for n in new if n not in old]),
                             (result.removed, [n for n in old if n not in new]),
                             (result.changed, [n for n in new if n in old and new[n] != old[n]])):
            if names:
                table[category] = names
    old_slots = set(before.slots.filled)
    result.slots_filled = [f"{s.kind}[{s.index}]={s.name}" for s in after.slots.filled if s not in old_slots]
    result.task_changed = before.task != after.task
    if list(before.operators) != list(after.operators) and not (result.added.get("operators") or result.removed.get("operators")):
        result.changed.setdefault("operator order", []).extend(after.operators)
    return result
