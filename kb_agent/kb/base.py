"""The KnowledgeBase: what the agent knows of its world, and how that knowledge changed.

It holds a PDDL domain and task as plain objects (types, entities, predicates, numeric
fluents, operators, initial state, goal) plus the placeholder slots novelties fill. Every
change goes through a method that checks it and records it in ``history`` with its
provenance, so a run can show how the knowledge grew, novelty after novelty.

>>> kb = KnowledgeBase("toy")
>>> kb.add_type(EntityType("item"))
>>> kb.add_entity(Entity("stone", "item", constant=True))
>>> kb.add_fluent(Fluent("count", (("?x", "item"),)))
>>> sorted(kb.universe()["item"])
['stone']
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, replace
from typing import Iterable

from kb_agent.errors import KBAgentError
from kb_agent.kb.elements import (
    Entity, EntityType, Fluent, Operator, Predicate, Provenance, RawSection, Task,
)
from kb_agent.kb.effects import ForallEffect, walk
from kb_agent.kb.formulas import Atom, Equals, FluentRef, Quantified
from kb_agent.kb.requirements import needed_requirements
from kb_agent.kb.slots import PlaceholderSlots, Slot
from kb_agent.kb.state import State, Universe, holds


def _era(provenance: Provenance | str) -> str:
    """The novelty a change is made in (``initial``: the world as it was)."""
    provenance = Provenance.parse(provenance)
    return provenance.novelty or provenance.origin


def same_parts(kept: tuple, parts: tuple) -> bool:
    """Whether two tuples hold the very same objects, in order: a KB's parts are immutable, so
    what is worked out of them (its universe, its domain text) holds while they are the same
    objects, which is cheaper to tell than equal ones."""
    return len(kept) == len(parts) and all(a is b for a, b in zip(kept, parts))


def operator_era(op: Operator) -> str:
    """The novelty an operator's current version was made in: the last it was revised in, or
    its provenance's."""
    return op.meta.revised or _era(op.provenance)


class KBError(KBAgentError):
    """A change that would make the KnowledgeBase inconsistent."""


@dataclass(frozen=True)
class Change:
    """One entry of the KB's history."""

    action: str  # added | replaced | disabled | reinstated | annotated | reserved | filled | restored
    kind: str  # type | entity | predicate | fluent | operator | action | slot | slots
    name: str
    provenance: Provenance


class KnowledgeBase:
    """A PDDL domain + task as plain, typed objects, with provenance and history."""

    def __init__(self, domain: str, problem: str = "task") -> None:
        self.domain = domain
        self.problem = problem
        self.types: dict[str, EntityType] = {}
        self.entities: dict[str, Entity] = {}
        self.predicates: dict[str, Predicate] = {}
        self.fluents: dict[str, Fluent] = {}
        self.operators: dict[str, Operator] = {}
        self.task = Task(problem)
        self.declared_requirements: tuple[str, ...] = ()
        self.raw_sections: list[RawSection] = []
        self.slots = PlaceholderSlots()
        # primitive env actions the agent knows, name -> provenance (recorded at first contact)
        self.actions: dict[str, Provenance] = {}
        self.history: list[Change] = []

    # --- growing the KB -------------------------------------------------------------

    def add_type(self, type_: EntityType) -> None:
        if type_.name in self.types or type_.name == "object":
            raise KBError(f"type {type_.name!r} already exists")
        if type_.parent != "object" and type_.parent not in self.types:
            raise KBError(f"type {type_.name!r}: unknown parent type {type_.parent!r}")
        self.types[type_.name] = type_
        self._record("added", "type", type_.name, type_.provenance)

    def add_entity(self, entity: Entity) -> None:
        if entity.name in self.entities:
            raise KBError(f"entity {entity.name!r} already exists")
        self._check_type(entity.type, f"entity {entity.name!r}")
        self.entities[entity.name] = entity
        self._record("added", "entity", entity.name, entity.provenance)

    def add_predicate(self, predicate: Predicate) -> None:
        self._check_new_symbol(predicate.name, predicate.params)
        self.predicates[predicate.name] = predicate
        self._record("added", "predicate", predicate.name, predicate.provenance)

    def add_fluent(self, fluent: Fluent) -> None:
        self._check_new_symbol(fluent.name, fluent.params)
        self.fluents[fluent.name] = fluent
        self._record("added", "fluent", fluent.name, fluent.provenance)

    def add_operator(self, op: Operator) -> None:
        if op.name in self.operators:
            raise KBError(f"operator {op.name!r} already exists; use replace_operator")
        self.check_operator(op)
        self.operators[op.name] = op
        self._record("added", "operator", op.name, op.provenance)

    def replace_operator(self, name: str, op: Operator, provenance: Provenance | str | None = None) -> None:
        """Put ``op`` in the place of operator ``name`` (same or new name); ``provenance``: of
        the change, where it is not the new operator's own (an initial operator narrowed by
        what was learned)."""
        self._operator(name)
        self.check_operator(op)
        self.operators = {(op.name if k == name else k): (op if k == name else v)
                          for k, v in self.operators.items()}
        self._record("replaced", "operator", name, provenance or op.provenance)

    def disable_operator(self, name: str, provenance: Provenance | str) -> None:
        """Keep operator ``name`` in the KB but hide it from the planner, saying which novelty
        retired it (its meta ``retired``: the first one, for one disabled again)."""
        op = self._operator(name)
        self.operators[name] = replace(op, enabled=False).with_meta(retired=op.meta.retired or _era(provenance))
        self._record("disabled", "operator", name, provenance)

    def reinstate_operator(self, name: str, provenance: Provenance | str) -> None:
        """Enable again operator ``name``, a version kept disabled, by the evidence of
        ``provenance``'s novelty (a world it held in is back); its era stays its own."""
        op = self._operator(name)
        self.operators[name] = replace(op, enabled=True).with_meta(retired=None)
        self._record("reinstated", "operator", name, provenance)

    def revise_operator(self, name: str, op: Operator, provenance: Provenance | str) -> str | None:
        """Put ``op``, the new version of operator ``name`` by the evidence of ``provenance``'s
        novelty, in its place. Where that is a later novelty than the one the current version
        was made or revised in, the current version is kept, disabled, beside it: a world it
        held in may come back. The kept version's name (``<name>_<era>_<n>``), or None where the
        revision refines a version of its own novelty in place (the model is still forming)."""
        old, era = self._operator(name), _era(provenance)
        if op.name != name:
            raise KBError(f"a revision of operator {name!r} keeps its name, got {op.name!r}")
        held = operator_era(old)
        kept = None
        if held != era:
            kept = self.fresh_operator_name(f"{name}_{re.sub(r'[^A-Za-z0-9_]', '_', held)}")
            # carried out as its successor is: no checkpoint of its own
            self.operators[kept] = replace(old, name=kept, enabled=False).with_meta(retired=era, successor=name,
                                                                                   executor=None)
            self._record("added", "operator", kept, old.provenance)
            self._record("disabled", "operator", kept, provenance)
        self.replace_operator(name, op.with_meta(revised=None if era == _era(op.provenance) else era), provenance)
        return kept

    def set_operator_meta(self, name: str, **meta) -> None:
        """Set facts of an operator's :class:`~kb_agent.kb.elements.OperatorMeta` (None clears one)."""
        op = self._operator(name)
        self.operators[name] = op.with_meta(**meta)
        self._record("annotated", "operator", name, op.provenance)

    def set_provenance(self, kind: str, name: str, provenance: Provenance | str) -> None:
        """Say where an element already in the KB came from (e.g. read back from a file)."""
        table = {"type": self.types, "entity": self.entities, "predicate": self.predicates,
                 "fluent": self.fluents, "operator": self.operators}.get(kind)
        if table is None or name not in table:
            raise KBError(f"no {kind} named {name!r}")
        table[name] = replace(table[name], provenance=Provenance.parse(provenance))
        self._record("annotated", kind, name, provenance)

    def add_action(self, name: str, provenance: Provenance | str) -> None:
        """Record a primitive env action as known."""
        if name not in self.actions:
            self.actions[name] = Provenance.parse(provenance)
            self._record("added", "action", name, provenance)

    def reserve_slots(self, **capacity: int) -> None:
        """How many placeholder slots of each kind novelties may fill (``entity=12, action=24``)."""
        self.slots.reserve(**capacity)
        self._record("reserved", "slots", " ".join(f"{k}={n}" for k, n in capacity.items()), "initial")

    def fill_placeholder(self, kind: str, name: str, provenance: Provenance | str) -> Slot:
        slot = self.slots.fill(kind, name, provenance)
        self._record("filled", "slot", f"{kind}[{slot.index}]={name}", provenance)
        return slot

    def set_task(self, task: Task) -> None:
        self.task = task

    def fresh_operator_name(self, base: str, taken: Iterable[str] = ()) -> str:
        """``<base>_<n>`` with the least n >= 1 naming no operator of the KB (nor one in ``taken``)."""
        used = set(self.operators) | set(taken)
        n = 1
        while f"{base}_{n}" in used:
            n += 1
        return f"{base}_{n}"

    def _record(self, action: str, kind: str, name: str, provenance: Provenance | str) -> None:
        self.history.append(Change(action, kind, name, Provenance.parse(provenance)))

    # --- checks -----------------------------------------------------------------------

    def _operator(self, name: str) -> Operator:
        try:
            return self.operators[name]
        except KeyError:
            raise KBError(f"no operator named {name!r}; known: {', '.join(self.operators)}") from None

    def _check_type(self, type_: str, where: str) -> None:
        if type_ != "object" and type_ not in self.types:
            raise KBError(f"{where}: unknown type {type_!r}")

    def _check_new_symbol(self, name: str, params) -> None:
        if name in self.predicates or name in self.fluents:
            raise KBError(f"{name!r} is already a predicate or fluent")
        for var, type_ in params:
            self._check_type(type_, f"{name} parameter {var}")

    def check_operator(self, op: Operator) -> None:
        """Refuse an operator that names unknown symbols, misuses arity or leaves variables free."""
        for _, type_ in op.params:
            self._check_type(type_, f"operator {op.name!r}")
        bound = set(op.param_names)
        for node in (*walk(op.precondition), *(n for e in op.effects for n in walk(e))):
            if isinstance(node, (Quantified, ForallEffect)):
                bound |= {v for v, _ in node.params}
            self._check_node(node, bound, f"operator {op.name!r}")

    def _check_node(self, node, bound: set[str], where: str) -> None:
        if isinstance(node, Atom):
            symbol, table, kind = node.predicate, self.predicates, "predicate"
        elif isinstance(node, FluentRef):
            symbol, table, kind = node.fluent, self.fluents, "fluent"
        elif isinstance(node, Equals):
            self._check_args((node.left, node.right), bound, where)
            return
        else:
            return
        if symbol not in table:
            raise KBError(f"{where}: unknown {kind} {symbol!r}")
        if len(node.args) != table[symbol].arity:
            raise KBError(f"{where}: {kind} {symbol!r} takes {table[symbol].arity} arguments, got {len(node.args)}")
        self._check_args(node.args, bound, where)

    def _check_args(self, args: Iterable[str], bound: set[str], where: str) -> None:
        for arg in args:
            if arg.startswith("?") and arg not in bound:
                raise KBError(f"{where}: variable {arg} is not a parameter")
            if not arg.startswith("?") and arg not in self.entities:
                raise KBError(f"{where}: unknown entity {arg!r}")

    # --- reading the KB -------------------------------------------------------------

    @property
    def requirements(self) -> tuple[str, ...]:
        """The declared PDDL requirements plus those the content needs."""
        return tuple(sorted(set(self.declared_requirements) | needed_requirements(self)))

    def universe(self) -> Universe:
        """Every type (and ``object``) mapped to its entities, subtypes included (worked out
        again only when a type or an entity is not the very object it was)."""
        parts = (*self.types.values(), None, *self.entities.values())
        kept = self.__dict__.get("_universe")
        if kept is not None and same_parts(kept[0], parts):
            return kept[1]
        universe = self._universe_of()
        self._universe = (parts, universe)
        return universe

    def _universe_of(self) -> Universe:
        result: dict[str, list[str]] = {"object": [], **{t: [] for t in self.types}}
        for entity in self.entities.values():
            type_ = entity.type
            while True:
                result.setdefault(type_, []).append(entity.name)
                if type_ == "object":
                    break
                type_ = self.types[type_].parent if type_ in self.types else "object"
        return {t: tuple(names) for t, names in result.items()}

    def enabled_operators(self) -> list[Operator]:
        return [op for op in self.operators.values() if op.enabled]

    def applicable(self, name: str, args: tuple[str, ...], state: State) -> bool:
        return self._operator(name).applicable(tuple(args), state, self.universe())

    def apply(self, name: str, args: tuple[str, ...], state: State) -> State:
        return self._operator(name).apply(tuple(args), state, self.universe())

    def simulate(self, plan: Iterable[tuple[str, tuple[str, ...]]], state: State | None = None) -> tuple[State, int | None]:
        """Apply a plan with the KB's own semantics. Returns the final state and the index of
        the first inapplicable step (None when every step applied)."""
        state = self.task.init if state is None else state
        universe = self.universe()
        for i, (name, args) in enumerate(plan):
            op = self._operator(name)
            if not op.applicable(tuple(args), state, universe):
                return state, i
            state = op.apply(tuple(args), state, universe)
        return state, None

    def validate_plan(self, plan: Iterable[tuple[str, tuple[str, ...]]], state: State | None = None) -> bool:
        """Whether the plan applies step by step from ``state`` (default: the initial state)
        and reaches the goal."""
        final, failed = self.simulate(plan, state)
        return failed is None and holds(self.task.goal, final, self.universe())

    # --- snapshots, equality, diff --------------------------------------------------

    def snapshot(self) -> KnowledgeBase:
        """An independent copy (elements are frozen, so only the containers are copied)."""
        kb = copy.copy(self)
        for attr in ("types", "entities", "predicates", "fluents", "operators", "actions"):
            setattr(kb, attr, dict(getattr(self, attr)))
        kb.raw_sections = list(self.raw_sections)
        kb.slots = self.slots.copy()
        kb.history = list(self.history)
        return kb

    def restore(self, snapshot: KnowledgeBase, keep_names: bool = False) -> None:
        """Make this KB equal to an earlier snapshot of it, in place (for objects holding it),
        recording the rollback in the history. With ``keep_names``, what it named since (types,
        entities, predicates, fluents, actions, the slots they fill) stays: a rollback undoes
        hypotheses (operators, the task), not what was seen, which the agent's evidence names."""
        kept = self.history
        names = (self.types, self.entities, self.predicates, self.fluents, self.actions, self.slots)
        copy_of = snapshot.snapshot()
        self.__dict__.update(copy_of.__dict__)
        if keep_names:
            self.types, self.entities, self.predicates, self.fluents, self.actions, self.slots = names
        self.history = kept + [Change("restored", "kb", snapshot.domain, Provenance("rollback"))]

    def _content(self) -> tuple:
        return (self.domain, self.problem, self.types, self.entities, self.predicates, self.fluents,
                self.operators, list(self.operators), self.task, self.requirements,
                self.raw_sections, self.slots.capacity, self.slots.filled, self.actions)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, KnowledgeBase) and self._content() == other._content()

    __hash__ = None  # mutable

    def diff(self, other: KnowledgeBase):
        """What ``other`` adds, changes and removes relative to this KB (see :mod:`kb_agent.kb.diff`)."""
        from kb_agent.kb.diff import diff

        return diff(self, other)

    def __repr__(self) -> str:
        return (f"KnowledgeBase({self.domain!r}: {len(self.types)} types, {len(self.entities)} entities, "
                f"{len(self.predicates)} predicates, {len(self.fluents)} fluents, "
                f"{len(self.operators)} operators)")
