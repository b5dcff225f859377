"""What the planner keeps so as not to ask twice: answers by the PDDL text the engine reads
(:class:`PlanCache`, on disk when given a folder), and a KB's domain text while the KB is
unchanged (:class:`DomainTexts`)."""

from __future__ import annotations

import json
import re
from collections import deque
from dataclasses import asdict, dataclass, field
from pathlib import Path

from kb_agent.kb import KnowledgeBase, same_parts
from kb_agent.pddl import format_domain
from kb_agent.planning.result import PlanResult, PlanStatus, PlanStep


@dataclass
class PlanCache:
    """Plan results by content hash, in memory and optionally on disk (survives processes)."""

    directory: Path | None = None
    memory: dict[str, PlanResult] = field(default_factory=dict)
    hits: int = 0

    def get(self, key: str) -> PlanResult | None:
        result = self.memory.get(key)
        if result is None and self.directory is not None:
            path = self.directory / f"{key}.json"
            if path.is_file():
                data = json.loads(path.read_text())
                result = PlanResult(PlanStatus(data["status"]), tuple(PlanStep(s["operator"], tuple(s["args"]))
                                    for s in data["plan"]), data["engine"], data["seconds"], data["message"],
                                    warnings=tuple(data.get("warnings", ())))
                self.memory[key] = result
        if result is not None:
            self.hits += 1
        return result

    def put(self, key: str, result: PlanResult) -> None:
        self.memory[key] = result
        if self.directory is not None:
            self.directory.mkdir(parents=True, exist_ok=True)
            data = asdict(result) | {"status": result.status.value}
            tmp = self.directory / f"{key}.json.tmp"
            tmp.write_text(json.dumps(data))
            tmp.replace(self.directory / f"{key}.json")


def uncommented(text: str) -> str:
    """PDDL text as the engine reads it: without comments (an operator's meta comment, e.g.
    its support, changes with every run that confirms it, and must not cost a new plan)."""
    lines = (line.rstrip() for line in _COMMENT.sub("", text).splitlines())
    return "\n".join(line for line in lines if line)


_COMMENT = re.compile(r";[^\n]*")


class DomainTexts:
    """A KB's domain as the engine reads it (:func:`uncommented`), kept for the last few KBs
    written: the KB's parts are immutable, so a KB made of the very same part objects (its
    name, declared requirements, types, entities, predicates, fluents, raw sections,
    operators and goal: all the text depends on) has the same text. An unchanged KB is then
    not written again for every episode's plan, nor its requirements worked out again."""

    def __init__(self, size: int = 8):
        self._kept: deque[tuple[tuple, str]] = deque(maxlen=size)

    def text(self, kb: KnowledgeBase) -> str:
        parts = (kb.domain, kb.declared_requirements, kb.task.goal, *kb.types.values(), None,
                 *kb.entities.values(), None, *kb.predicates.values(), None, *kb.fluents.values(), None,
                 *kb.raw_sections, None, *kb.operators.values())
        for kept, text in self._kept:
            if same_parts(kept, parts):
                return text
        text = uncommented(format_domain(kb))
        self._kept.append((parts, text))
        return text


__all__ = ["DomainTexts", "PlanCache", "uncommented"]
