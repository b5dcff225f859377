"""The detector d: from the env's documented ``info`` to a symbolic state in the KB's terms.

Only the documented fields are read (inventory, selected, facing, world, states). What the
env reports that the KB does not know (entities, entity states, actions) is collected in
:class:`Unknowns`, never silently dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from kb_agent.agent.spec import DetectorMap
from kb_agent.kb import Atom, FluentRef, KnowledgeBase, State


@dataclass
class Unknowns:
    """Things the world shows that the KB has no name for."""

    entities: set[str] = field(default_factory=set)
    states: set[str] = field(default_factory=set)  # entity states (info's states)
    actions: set[str] = field(default_factory=set)

    def __bool__(self) -> bool:
        return bool(self.entities or self.states or self.actions)

    def as_dict(self) -> dict[str, list[str]]:
        return {"entities": sorted(self.entities), "states": sorted(self.states), "actions": sorted(self.actions)}


@dataclass
class Detector:
    """Reads ``info`` into KB terms; one per KB (it follows the KB as the KB grows)."""

    kb: KnowledgeBase
    names: DetectorMap = field(default_factory=DetectorMap)

    def state(self, info: Mapping[str, Any]) -> State:
        """The symbolic state: facing, holding, world and inventory counts, entity states."""
        known, predicates = self.kb.entities, self.kb.predicates
        n = self.names
        atoms = set()
        facing = info.get("facing") or n.nothing
        if facing in known and n.facing in predicates:
            atoms.add(Atom(n.facing, (facing,)))
        selected = info.get("selected") or n.nothing
        if selected in known and n.selected in predicates:  # a domain may have no `holding`
            atoms.add(Atom(n.selected, (selected,)))
        for entity, states in (info.get("states") or {}).items():
            atoms |= {Atom(s, (entity,)) for s in states if s in self.kb.predicates and entity in known}
        values = {}
        for fluent, counts in ((n.world, info.get("world") or {}), (n.inventory, info.get("inventory") or {})):
            if fluent not in self.kb.fluents:
                continue
            for entity in known:
                values[FluentRef(fluent, (entity,))] = int(counts.get(entity, 0))
        return State(frozenset(atoms), values)

    def info(self, state: State, like: Mapping[str, Any]) -> dict[str, Any]:
        """The documented ``info`` fields a symbolic state says (the inverse of :meth:`state`,
        as far as it goes), with the counts and entity states an info the world gave
        (``like``) shows: where a state the KB predicts, not one seen, is to be set up in the
        world (a learning episode's start). Nothing selected is None, as the world says it."""
        n, atoms = self.names, state.atoms
        one = lambda predicate: next((a.args[0] for a in atoms if a.predicate == predicate), None)  # noqa: E731
        selected = one(n.selected)
        shown = {s for found in (like.get("states") or {}).values() for s in found}
        states: dict[str, list[str]] = {}
        for atom in sorted(atoms, key=str):
            if atom.predicate in shown and len(atom.args) == 1:
                states.setdefault(atom.args[0], []).append(atom.predicate)
        counts = lambda fluent, field: {e: int(state.values.get(FluentRef(fluent, (e,)), v))  # noqa: E731
                                        for e, v in like[field].items()}  # the KB's count, or the one seen
        return {"inventory": counts(n.inventory, "inventory"), "selected": None if selected == n.nothing else selected,
                "facing": one(n.facing), "world": counts(n.world, "world"), "states": states}

    def observed_init(self, init: State, info: Mapping[str, Any]) -> State:
        """``init`` with what ``info`` shows put over it: the counts and the atoms of the
        predicates the detector reads (facing, holding, entity states) are taken as seen;
        everything else the domain's init says is kept."""
        seen = self.state(info)
        read = {self.names.facing, self.names.selected} | {s for states in (info.get("states") or {}).values()
                                                           for s in states}
        atoms = {a for a in init.atoms if a.predicate not in read} | seen.atoms
        return State(frozenset(atoms), {**init.values, **seen.values})

    def unknowns(self, info: Mapping[str, Any]) -> Unknowns:
        """Entities, states and actions present in the world but absent from the KB."""
        known = self.kb.entities
        seen = set(info.get("entity_names", ())) | set(info.get("item_names", ()))
        seen |= set(info.get("world") or {}) | set(info.get("inventory") or {})
        seen |= {x for x in (info.get("facing"), info.get("selected")) if x}
        states = info.get("states") or {}
        seen |= {e for e, s in states.items() if s}
        return Unknowns(
            entities={e for e in seen if e not in known},
            states={s for lst in states.values() for s in lst if s not in self.kb.predicates},
            actions={a for a in info.get("action_names", ()) if a not in self.kb.actions},
        )
