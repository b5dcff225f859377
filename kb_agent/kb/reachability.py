"""Relaxed reachability over the KB's ground operators: what no plan can reach.

The relaxation ignores deletes and every precondition it cannot read as a fact (negations,
disjunctions, comparisons between two expressions), and reads a count as able to go up (or
down) once some reachable ground operator may increase (or decrease) it. Each of these only
adds what is reachable, so a fact it calls unreachable is unreachable for any planner: a
proof, not a guess. A conditional effect is relaxed to take effect whenever its operator does.

One thing deletes do tell is kept (:func:`never_applicable`): an atom no reachable operator
deletes is, once true, true for good. An operator that needs it false can then run only
where it was never made true: never, if it holds at the start; else only after operators
that do not surely add it, so what else it needs must be reachable with those alone (a
recipe that needs a station unharmed, where the only source of an ingredient harms the
station and nothing reachable repairs it).

A fact is a string node: an atom as PDDL (``(holding X)``), or a count and a direction
(``(inventory I) up``).

With ``DOMAIN_DIR`` a domain directory, ``state`` a state of it, and ``I`` an item that
``state`` holds none of and no reachable operator increases (placeholders, not shipped
names):

>>> from kb_agent.pddl import read_dir                          # doctest: +SKIP
>>> refutation(read_dir(DOMAIN_DIR), state)                     # doctest: +SKIP
'relaxed-unreachable: (>= (inventory I) 1)'
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Iterator

from kb_agent.kb.effects import Add, Delete, ForallEffect, NumericEffect, When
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
    forbids: frozenset[str] = frozenset()  # atoms its precondition needs false
    adds: frozenset[str] = frozenset()  # atoms it surely makes true (not conditionally)
    deletes: frozenset[str] = frozenset()  # atoms it may make false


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
    """Every fact a ground effect list may make true (conditional effects as if their conditions held)."""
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


def _deleted(effects, universe) -> Iterator[str]:
    """Every atom a ground effect list may make false (conditional effects as if their conditions held)."""
    for effect in effects:
        if isinstance(effect, Delete):
            yield str(effect.atom)
        elif isinstance(effect, When):
            yield from _deleted(effect.effects, universe)
        elif isinstance(effect, ForallEffect):
            for binding in bindings(effect.params, universe):
                yield from _deleted(tuple(e.bind(binding) for e in effect.effects), universe)


def _negated(parts) -> frozenset[str]:
    """The atoms a conjunction's parts need false."""
    return frozenset(str(p.body) for p in parts if isinstance(p, Not) and isinstance(p.body, Atom))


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
            parts = [p.bind(binding) for p in conjuncts(op.precondition)]
            effects = tuple(e.bind(binding) for e in op.effects)
            ground.append(Ground((op.name, args), {f: part for part in parts if (f := fact(part)) is not None},
                                 frozenset(_given(effects, universe)), _negated(parts),
                                 frozenset(str(e.atom) for e in effects if isinstance(e, Add)),
                                 frozenset(_deleted(effects, universe))))
    return ground


def reached(ground: list[Ground], state: State, given: frozenset[str] = frozenset()) -> set[str]:
    """Every fact the relaxation reaches from ``state`` (a fixpoint over ``ground``), with the
    facts ``given`` granted from the start."""
    return _fixpoint(ground, state, given)[0]


def _fixpoint(ground: list[Ground], state: State, given: frozenset[str] = frozenset()) -> tuple[set[str], list[Ground]]:
    """The facts the relaxation reaches from ``state`` (and ``given``), and the operators it reaches."""
    facts = {str(a) for a in state.atoms} | given
    waiting, fired = list(ground), []
    changed = True
    while changed:
        changed, left = False, []
        for op in waiting:
            if _ready(op.needs, facts, state):
                changed |= not op.gives <= facts
                facts |= op.gives
                fired.append(op)
            else:
                left.append(op)
        waiting = left
    return facts, fired


def fact_layers(ground: list[Ground], state: State) -> dict[str, int]:
    """Each fact the relaxation reaches from ``state``, with the first layer it is reached in:
    0 for what holds, else one more than the latest fact its earliest operator needs (the
    relaxed plan graph's levels: a lower bound on the steps of any plan that makes it true)."""
    layers = {str(a): 0 for a in state.atoms}
    waiting, layer = list(ground), 0
    while waiting:
        facts, left, new = set(layers), [], {}
        for op in waiting:
            if _ready(op.needs, facts, state):
                new.update({f: layer + 1 for f in op.gives if f not in layers})
            else:
                left.append(op)
        if not new and len(left) == len(waiting):
            break
        layers.update(new)
        waiting, layer = left, layer + 1
    return layers


def depth(layers: dict[str, int], formula, state: State) -> int | None:
    """The relaxed layer by which every part of ``formula`` that reads as a fact holds (0:
    all hold in ``state``; None: a part the relaxation never reaches)."""
    deepest = 0
    for part in conjuncts(formula):
        if holds(part, state):
            continue
        node = fact(part)
        if node is not None:
            if node not in layers:
                return None
            deepest = max(deepest, layers[node])
    return deepest


def _ready(needs: dict[str, object], facts: set[str], state: State) -> bool:
    return all(f in facts or holds(p, state) for f, p in needs.items())


def never_applicable(ground: list[Ground], state: State, goal=None) -> tuple[list[Ground], list[tuple[Ground, str]]]:
    """The operators of ``ground`` left once those that can never run are taken out, and
    those taken out with the atom that stops them: each needs an atom false that no
    remaining reachable operator deletes, and it holds in ``state`` or what else the
    operator needs cannot be reached without an operator that surely adds it (repeated
    until nothing more is taken out: a removed operator deletes nothing). ``goal``: a
    pseudo-operator (``Ground``) for the goal, checked the same way (its removal is then in
    the list)."""
    alive, removed, start = list(ground), [], {str(a) for a in state.atoms}
    while True:
        facts, fired = _fixpoint(alive, state)
        deletable = frozenset().union(*(op.deletes for op in fired))
        without: dict[str, set[str]] = {}  # atom -> what is reached with no operator that surely adds it
        out = []
        for op in [*fired, *([goal] if goal is not None else [])]:  # the others cannot run anyway
            # an atom never true (not at the start, never given) is false for good: no bar
            for atom in sorted(a for a in op.forbids - deletable if a in start or a in facts):
                if atom not in without and atom not in start:
                    without[atom] = reached([o for o in alive if atom not in o.adds], state)
                if atom in start or not _ready(op.needs, without[atom], state):
                    out.append((op, atom))
                    break
        if not out:
            return alive, removed
        gone = {id(op) for op, _ in out}
        alive = [op for op in alive if id(op) not in gone]
        removed += out
        if goal is not None and id(goal) in gone:
            return alive, removed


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
    parts = list(conjuncts(kb.task.goal))
    goal = Ground(("goal", ()), {f: p for p in parts if (f := fact(p)) is not None}, frozenset(), _negated(parts))
    alive, removed = never_applicable(ground, state, goal)
    plain = {id(op) for op in _fixpoint(ground, state)[1]}  # named: those the plain relaxation had running
    stopped = [f"{' '.join((op.key[0], *op.key[1]))} needs (not {atom})" for op, atom in removed if id(op) in plain]
    because = f" (never applicable: {', '.join(stopped[:3])}{', ...' if len(stopped) > 3 else ''})" if stopped else ""
    if any(op is goal for op, _ in removed):
        atom = next(atom for op, atom in removed if op is goal)
        return f"relaxed-unreachable: (not {atom}) with the rest of the goal{because}"
    missing = missing_goals(kb, state, reached(alive, state))
    return f"relaxed-unreachable: {', '.join(str(p) for _, p in missing)}{because}" if missing else None
