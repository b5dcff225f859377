"""Symbolic states and the KB's own semantics of conditions and effects.

A :class:`State` is a set of true ground atoms plus the values of ground numeric fluents.
Fluents without a value are *undefined* (PDDL gives numeric fluents no default): a
comparison that reads one is false, an effect that updates one leaves it undefined.
"""

from __future__ import annotations

import itertools
import operator as _op
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping

from kb_agent.kb.effects import Add, Delete, Effect, ForallEffect, NumericEffect, When
from kb_agent.kb.formulas import (
    And, Atom, Compare, Equals, FluentRef, Formula, Imply, Not, Num, NumExpr, Number, Or, Quantified,
)

# type name -> the entities of that type (subtypes included); used by quantifiers
Universe = Mapping[str, tuple[str, ...]]


@dataclass(frozen=True)
class State:
    """An immutable symbolic state: true ground atoms and ground fluent values."""

    atoms: frozenset[Atom] = frozenset()
    values: Mapping[FluentRef, Number] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "values", dict(self.values))

    def __hash__(self) -> int:
        # states key the transition log and every search's seen set: hashed once, the hash
        # kept beside the fields (not one of them, and not pickled: str hashes differ per process)
        cached = self.__dict__.get("_hash")
        if cached is None:
            cached = hash((self.atoms, frozenset(self.values.items())))
            object.__setattr__(self, "_hash", cached)
        return cached

    def __reduce__(self):
        return State, (self.atoms, self.values)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, State) and self.atoms == other.atoms and self.values == other.values

    def value(self, ref: FluentRef) -> Number | None:
        return self.values.get(ref)

    def with_changes(self, add: Iterable[Atom] = (), delete: Iterable[Atom] = (),
                     values: Mapping[FluentRef, Number] | None = None) -> State:
        atoms = (self.atoms - frozenset(delete)) | frozenset(add)
        return State(atoms, {**self.values, **(values or {})})

    def to_data(self) -> dict[str, list]:
        """The one JSON form of a state: ``{"atoms": [[pred, arg, ...]], "values": [[fluent, arg, ..., v]]}``."""
        return {"atoms": sorted([a.predicate, *a.args] for a in self.atoms),
                "values": sorted([r.fluent, *r.args, v] for r, v in self.values.items())}

    @classmethod
    def from_data(cls, data: dict | list) -> State:
        """A state from :meth:`to_data`'s form (or the ``[atoms, values]`` pair older files hold)."""
        atoms, values = (data["atoms"], data["values"]) if isinstance(data, dict) else data
        return cls(frozenset(Atom(a[0], tuple(a[1:])) for a in atoms),
                   {FluentRef(v[0], tuple(v[1:-1])): v[-1] for v in values})

    def __str__(self) -> str:
        facts = sorted(map(str, self.atoms))
        nums = sorted(f"(= {ref} {val})" for ref, val in self.values.items())
        return " ".join(facts + nums)


_COMPARE: dict[str, Callable[[Number, Number], bool]] = {
    "<": _op.lt, "<=": _op.le, "=": _op.eq, ">=": _op.ge, ">": _op.gt,
}
_ARITH: dict[str, Callable[[Number, Number], Number]] = {
    "+": _op.add, "-": _op.sub, "*": _op.mul, "/": _op.truediv,
}


def evaluate(expr: NumExpr, state: State) -> Number | None:
    """The value of a ground numeric expression, or None when a fluent in it is undefined."""
    if isinstance(expr, Num):
        return expr.value
    if isinstance(expr, FluentRef):
        return state.values.get(expr)
    values = [evaluate(a, state) for a in expr.args]
    if any(v is None for v in values):
        return None
    if expr.op == "-" and len(values) == 1:
        return -values[0]
    result = values[0]
    for v in values[1:]:
        if expr.op == "/" and v == 0:
            return None
        result = _ARITH[expr.op](result, v)
    return _tidy(result)


def _tidy(value: Number) -> Number:
    """Keep integral results integral so counts stay counts."""
    return int(value) if isinstance(value, float) and value.is_integer() else value


def holds(formula: Formula, state: State, universe: Universe | None = None) -> bool:
    """Whether a ground formula is true in a state (quantifiers range over ``universe``)."""
    if isinstance(formula, Atom):
        return formula in state.atoms
    if isinstance(formula, And):
        return all(holds(p, state, universe) for p in formula.parts)
    if isinstance(formula, Compare):
        left, right = evaluate(formula.left, state), evaluate(formula.right, state)
        return left is not None and right is not None and _COMPARE[formula.op](left, right)
    if isinstance(formula, Not):
        return not holds(formula.body, state, universe)
    if isinstance(formula, Or):
        return any(holds(p, state, universe) for p in formula.parts)
    if isinstance(formula, Imply):
        return not holds(formula.condition, state, universe) or holds(formula.consequence, state, universe)
    if isinstance(formula, Equals):
        return formula.left == formula.right
    if isinstance(formula, Quantified):
        test = any if formula.quantifier == "exists" else all
        return test(holds(formula.body.bind(b), state, universe)
                    for b in bindings(formula.params, universe or {}))
    raise TypeError(f"not a formula: {formula!r}")


def bindings(params: tuple[tuple[str, str], ...], universe: Universe) -> Iterable[dict[str, str]]:
    """Every assignment of entities to typed variables."""
    names = [name for name, _ in params]
    domains = [universe.get(type_, ()) for _, type_ in params]
    for combo in itertools.product(*domains):
        yield dict(zip(names, combo))


def apply(effects: tuple[Effect, ...], state: State, universe: Universe | None = None) -> State:
    """The state after ground effects, all evaluated in the state before (PDDL semantics:
    deletes first, then adds, so an atom both deleted and added stays true)."""
    adds: list[Atom] = []
    deletes: list[Atom] = []
    updates: dict[FluentRef, Number] = {}
    for effect in _flatten(effects, state, universe or {}):
        if isinstance(effect, Add):
            adds.append(effect.atom)
        elif isinstance(effect, Delete):
            deletes.append(effect.atom)
        else:
            new = _numeric_update(effect, state, updates)
            if new is not None:
                updates[effect.fluent] = new
    return state.with_changes(adds, deletes, updates)


def _numeric_update(effect: NumericEffect, state: State, updates: dict) -> Number | None:
    delta = evaluate(effect.value, state)
    if delta is None:
        return None
    if effect.op == "assign":
        return delta
    # several effects on one fluent accumulate (e.g. two increases of total-cost)
    current = updates.get(effect.fluent, state.values.get(effect.fluent))
    if current is None:
        return None
    combine = {"increase": _op.add, "decrease": _op.sub,
               "scale-up": _op.mul, "scale-down": _op.truediv}[effect.op]
    if effect.op == "scale-down" and delta == 0:
        return None
    return _tidy(combine(current, delta))


def _flatten(effects: tuple[Effect, ...], state: State, universe: Universe) -> Iterable[Effect]:
    for effect in effects:
        if isinstance(effect, When):
            if holds(effect.condition, state, universe):
                yield from _flatten(effect.effects, state, universe)
        elif isinstance(effect, ForallEffect):
            for b in bindings(effect.params, universe):
                yield from _flatten(tuple(e.bind(b) for e in effect.effects), state, universe)
        else:
            yield effect
