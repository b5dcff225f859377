"""Relaxed reachability over the KB's ground operators: what no plan can reach.

The relaxation ignores deletes and every precondition it cannot read as a fact (negations,
disjunctions, comparisons between two expressions), and reads a count as able to go up (or
down) once some reachable ground operator may increase (or decrease) it. Each of these only
adds what is reachable, so a fact it calls unreachable is unreachable for any planner: a
proof, not a guess. A conditional effect is relaxed to fire whenever its operator does.

A fact is a string node: an atom as PDDL (``(holding axe)``), or a count and a direction
(``(inventory plank) up``).

>>> from kb_agent.pddl import read_dir                          # doctest: +SKIP
>>> refutation(read_dir("domains/pogostick"), state)             # doctest: +SKIP
'relaxed-unreachable: (>= (inventory bowl) 1)'
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Iterator

from kb_agent.kb.effects import Add, ForallEffect, NumericEffect, When
from kb_agent.kb.formulas import And, Atom, Compare, FluentRef, Not, Num, Or, conjuncts
from kb_agent.kb.state import State, bindings, holds

MAX_GROUNDINGS = 20_000  # ground operators considered; past it nothing is called unreachable
_UP, _DOWN = ("up",), ("down",)


@dataclass(frozen=True)
class Ground:
    """One ground operator in the relaxation: what it needs (fact -> the precondition part it
    stands for) and every fact it may give."""

    key: tuple[str, tuple[str, ...]]
    needs: dict[str, object]
    gives: frozenset[str]


def fact(part) -> str | None:
    """The node a ground precondition or goal part stands for, or None where the relaxation
    takes it as satisfied (it cannot read it as one fact)."""
    if isinstance(part, Atom):
        return str(part)
    if isinstance(part, Compare):
        for count, bound, op in ((part.left, part.right, part.op), (part.right, part.left, _MIRROR.get(part.op))):
            if isinstance(count, FluentRef) and isinstance(bound, Num) and op in _DIRECTION:
                return f"{count} {_DIRECTION[op]}"
    return None


_DIRECTION = {">=": "up", ">": "up", "<=": "down", "<": "down"}  # "=" may need either: not read
_MIRROR = {">=": "<=", ">": "<", "<=": ">=", "<": ">"}


def _given(effects, universe) -> Iterator[str]:
    """Every fact a ground effect list may make true (conditional effects as if they fire)."""
    for effect in effects:
        if isinstance(effect, Add):
            yield str(effect.atom)
        elif isinstance(effect, NumericEffect):
            yield from (f"{effect.fluent} {d}" for d in _directions(effect))
        elif isinstance(effect, When):
            yield from _given(effect.effects, universe)
        elif isinstance(effect, ForallEffect):
            for binding in bindings(effect.params, universe):
                yield from _given(tuple(e.bind(binding) for e in effect.effects), universe)


def _directions(effect: NumericEffect) -> tuple[str, ...]:
    """Which ways a numeric effect may move its count (both where the amount is not a constant)."""
    if isinstance(effect.value, Num) and effect.op in ("increase", "decrease"):
        sign = effect.value.value if effect.op == "increase" else -effect.value.value
        return _UP if sign > 0 else _DOWN if sign < 0 else ()
    return ("up", "down")


def ground_operators(kb) -> list[Ground] | None:
    """The KB's enabled operators, ground over its universe; None past ``MAX_GROUNDINGS``
    (a domain the relaxation is too big for says nothing rather than something unsound)."""
    universe, ground = kb.universe(), []
    for op in kb.enabled_operators():
        domains = [universe.get(type_, ()) for _, type_ in op.params]
        for args in itertools.product(*domains):
            if len(ground) >= MAX_GROUNDINGS:
                return None
            binding = op.binding(args)
            needs = {f: part for p in conjuncts(op.precondition) if (f := fact(part := p.bind(binding))) is not None}
            gives = frozenset(_given(tuple(e.bind(binding) for e in op.effects), universe))
            ground.append(Ground((op.name, args), needs, gives))
    return ground


def reached(ground: list[Ground], state: State) -> set[str]:
    """Every fact the relaxation reaches from ``state`` (a fixpoint over ``ground``)."""
    facts = {str(a) for a in state.atoms}
    waiting = list(ground)
    changed = True
    while changed:
        changed, left = False, []
        for op in waiting:
            if all(f in facts or holds(p, state) for f, p in op.needs.items()):
                changed |= not op.gives <= facts
                facts |= op.gives
            else:
                left.append(op)
        waiting = left
    return facts


def missing_goals(kb, state: State, facts: set[str]) -> list[tuple[str, object]]:
    """The goal's parts (fact, part) not in ``facts``, the relaxation's reach from ``state``."""
    goals = [(f, p) for p in conjuncts(kb.task.goal) if (f := fact(p)) is not None]
    return [(f, p) for f, p in goals if f not in facts and not holds(p, state)]


def contradiction(goal) -> str | None:
    """Why ``goal`` holds in no state at all, as written: its conjunction requires a part and
    that part's negation, an empty (or), or a false comparison of two numbers; else None.
    (Such a goal is no search's business: UP's writer even fails on it, simplified to false.)"""
    parts = set(_flat(goal))
    for part in sorted(parts, key=str):
        if isinstance(part, Not) and part.body in parts:
            return f"contradictory goal: {part.body} and {part}"
        if isinstance(part, Or) and not part.parts:
            return "contradictory goal: (or) holds in no state"
        if isinstance(part, Compare) and isinstance(part.left, Num) and isinstance(part.right, Num) \
                and not holds(part, State(frozenset(), {})):
            return f"contradictory goal: {part} is false"
    return None


def _flat(formula) -> Iterator:
    for part in conjuncts(formula):
        if isinstance(part, And):
            yield from _flat(part)
        else:
            yield part


def refutation(kb, state: State) -> str | None:
    """Why no plan reaches the KB's goal from ``state``: the goal contradicts itself
    (:func:`contradiction`), or the relaxation proves it (``relaxed-unreachable: <goal
    part>``); None where neither proves anything.

    The relaxation is sound only for the operators the KB models: a domain with sections it
    carries verbatim (processes, events, derived predicates) may reach more, and gets None."""
    contradicts = contradiction(kb.task.goal)
    if contradicts is not None or kb.raw_sections:
        return contradicts
    ground = ground_operators(kb)
    if ground is None:
        return None
    missing = missing_goals(kb, state, reached(ground, state))
    return f"relaxed-unreachable: {', '.join(str(p) for _, p in missing)}" if missing else None
