"""Diagnosis: from a failure record and the KB, what went wrong and what is new.

The report names the failed operator and its grounding, expected vs observed effects, the
entities, entity states and actions the world shows but the KB lacks, and the candidate
goal for learning. The unknown things are added to the KB in free placeholder slots
(entities for observation inputs, actions for policy outputs, goals for HER), with the
novelty's label as provenance. The agent never reads a novelty's ground truth; tests score
this report against it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from kb_agent.agent.detector import Detector, Unknowns
from kb_agent.agent.monitor import Failure
from kb_agent.agent.reachability import unreachable
from kb_agent.kb import Entity, KnowledgeBase, Predicate, SlotsFull


@dataclass
class Diagnosis:
    failure: Failure | None  # None: no plan exists (an impasse, not a failed operator)
    unknowns: Unknowns
    goal: list[str]  # the failed operator's expected changes (the learning goal), or the task's
    filled_slots: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    label: str = ""
    unreachable: list[str] = field(default_factory=list)  # goal facts no enabled operator reaches
    roots: list[str] = field(default_factory=list)  # facts on the way that nothing produces

    def as_dict(self) -> dict[str, Any]:
        f = self.failure
        failed = ({"kind": "no_plan", "operator": "", "args": [], "missing": [], "unexpected": [], "reason": ""}
                  if f is None else {"kind": f.kind.value, "operator": f.operator, "args": list(f.args),
                                     "missing": list(f.missing), "unexpected": list(f.unexpected),
                                     "reason": f.reason})
        return {"label": self.label, **failed, "unknown": self.unknowns.as_dict(), "goal": self.goal,
                "filled_slots": self.filled_slots, "warnings": self.warnings, "unreachable": self.unreachable,
                "roots": self.roots}

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.as_dict(), indent=2) + "\n")

    def __str__(self) -> str:
        f, u = self.failure, self.unknowns
        if f is None:
            lines = ["no plan from here: the planner cannot reach "
                     f"{', '.join(self.unreachable) or 'the goal'}",
                     f"  nothing produces: {', '.join(self.roots) or '-'}"]
        else:
            call = "(" + " ".join((f.operator, *f.args)) + ")"
            lines = [f"failed operator {call}: {f.kind.value}" + (f" ({f.reason})" if f.reason else ""),
                     f"  expected : {', '.join(f.missing) or '-'}",
                     f"  observed : {', '.join(f.unexpected) or '-'}"]
        lines += [f"  unknown entities: {', '.join(sorted(u.entities)) or '-'}",
                 f"  unknown states  : {', '.join(sorted(u.states)) or '-'}",
                 f"  unknown actions : {', '.join(sorted(u.actions)) or '-'}",
                 f"  learning goal   : {', '.join(self.goal) or '-'}"]
        if self.filled_slots:
            lines.append(f"  placeholder slots filled: {', '.join(self.filled_slots)}")
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)


def entity_type(kb: KnowledgeBase, detector: Detector) -> str:
    """The type new entities get: that of the world-count fluent's parameter."""
    fluent = kb.fluents.get(detector.names.world)
    return fluent.params[0][1] if fluent is not None and fluent.params else "object"


def diagnose_no_plan(kb: KnowledgeBase, detector: Detector, info: dict[str, Any], label: str,
                     start: Mapping[str, Any] | None = None) -> Diagnosis:
    """The diagnosis of an impasse with no plan: what the planner cannot reach and what is
    new; unknown entities, states and actions join the KB in slots."""
    report = diagnose(kb, detector, None, info, label, start)
    report.unreachable, report.roots = unreachable(kb, detector.state(info))  # in the KB's new words
    report.goal = report.unreachable
    return report


def diagnose(kb: KnowledgeBase, detector: Detector, failure: Failure | None, info: dict[str, Any],
             label: str, start: Mapping[str, Any] | None = None) -> Diagnosis:
    """The diagnosis of a failure; unknown entities, states and actions join the KB in slots.
    When entities or states join, the task's initial state takes what ``start`` (the info
    where the episode began) shows, so the KB's own problem plans in the new world too."""
    unknowns = detector.unknowns(info)
    goal = _goal_text(failure) if failure is not None else []
    report = Diagnosis(failure, unknowns, goal, label=label)
    provenance = f"novelty:{label}"
    type_ = entity_type(kb, detector)
    for name in sorted(unknowns.entities):
        kb.add_entity(Entity(name, type_, constant=True, provenance=provenance))
        _fill(kb, report, "entity", name, provenance)
    for state in sorted(unknowns.states):
        kb.add_predicate(Predicate(state, (("?x", type_),), provenance=provenance))
    for entity, states in sorted((info.get("states") or {}).items()):
        for state in states:
            if kb.predicates.get(state) and kb.predicates[state].provenance != "initial":
                _fill(kb, report, "goal", f"{state} {entity}", provenance)
    for action in sorted(unknowns.actions):
        kb.add_action(action, provenance)
        _fill(kb, report, "action", action, provenance)
    if start is not None and (unknowns.entities or unknowns.states):
        kb.set_task(replace(kb.task, init=detector.observed_init(kb.task.init, start)))
    return report


def _fill(kb: KnowledgeBase, report: Diagnosis, kind: str, name: str, provenance: str) -> None:
    if kb.slots.index_of(kind, name) is not None:
        return
    try:
        slot = kb.fill_placeholder(kind, name, provenance)
        report.filled_slots.append(f"{kind}[{slot.index}]={name}")
    except SlotsFull as err:  # the learner cannot see it; say so rather than fail the run
        report.warnings.append(str(err))


def _goal_text(failure: Failure) -> list[str]:
    before, expected = failure.before, failure.expected
    goal = [f"+{a}" for a in sorted(expected.atoms - before.atoms, key=str)]
    goal += [f"-{a}" for a in sorted(before.atoms - expected.atoms, key=str)]
    for ref in sorted(expected.values, key=str):
        old, new = before.values.get(ref), expected.values[ref]
        if old != new:
            goal.append(f"{ref} {'>=' if old is None or new > old else '<='} {new}")
    return goal
