"""A projection of the KB to plan on when the full model's search is lost: the counts that
only gate actions held static.

A learned operator carries every count its executor's runs changed on the way (a learned
``approach`` that removed an obstacle X each time decreases ``(world X)`` and increases the
free cells' count). Such a count is tested only as a lower bound, ``(>= (world ?to) 1)``,
yet it makes every state after an approach a new one. A greedy search on a plateau then
meets no state twice, and the full model's search can take many times as long as the same
model's without those counts (measured: docs/decisions/evidence.md).

A function is held static when no goal, metric or effect value reads it, every test of it
is a lower bound on a constant (``>=`` or ``>``), and every effect on it is an increase or
a decrease. Holding it static is neither sound nor complete (a decrease that uses the last
of an entity up is forgotten; an increase that makes a test true is lost), so the planner keeps a
plan of the projection only when the full model confirms it (``KnowledgeBase.simulate``),
and asks the full model otherwise.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Iterator

from kb_agent.kb import KnowledgeBase
from kb_agent.kb.effects import ForallEffect, NumericEffect, When, walk
from kb_agent.kb.formulas import And, Compare, FluentRef, Imply, Not, Num, Or, Quantified
from kb_agent.pddl import metric_functions

_LOWER_BOUNDS = {(">=", "left"), (">", "left"), ("<=", "right"), ("<", "right")}  # op, side of the fluent


def gating_functions(kb: KnowledgeBase) -> frozenset[str]:
    """The functions that only gate actions (see the module docstring), lowercased."""
    if kb.raw_sections:  # what a section the KB does not model reads is unknown
        return frozenset()
    ops = kb.enabled_operators()
    read = {n.fluent.lower() for n in walk(kb.task.goal) if isinstance(n, FluentRef)}
    if kb.task.metric is not None:
        read |= {name.lower() for name in metric_functions(kb.task.metric)}
    changed: set[str] = set()
    for op in ops:
        for node in (n for effect in op.effects for n in walk(effect)):
            if isinstance(node, NumericEffect):
                changed.add(node.fluent.fluent.lower())
                read |= {n.fluent.lower() for n in walk(node.value) if isinstance(n, FluentRef)}
                if node.op not in ("increase", "decrease") or not isinstance(node.value, Num):
                    read.add(node.fluent.fluent.lower())
    conditions = [op.precondition for op in ops]
    conditions += [e.condition for op in ops for effect in op.effects for e in walk(effect) if isinstance(e, When)]
    for test, positive in (t for condition in conditions for t in _tests(condition, True)):
        if not (positive and _lower_bound(test)):
            read |= {n.fluent.lower() for n in walk(test) if isinstance(n, FluentRef)}
    return frozenset(changed - read)


def _tests(formula, positive: bool) -> Iterator[tuple[Compare, bool]]:
    """The comparisons in ``formula``, each with whether it is asked to hold (not negated)."""
    if isinstance(formula, Compare):
        yield formula, positive
    elif isinstance(formula, Not):
        yield from _tests(formula.body, not positive)
    elif isinstance(formula, Imply):
        yield from _tests(formula.condition, not positive)
        yield from _tests(formula.consequence, positive)
    elif isinstance(formula, (And, Or)):
        for part in formula.parts:
            yield from _tests(part, positive)
    elif isinstance(formula, Quantified):
        yield from _tests(formula.body, positive)


def _lower_bound(test: Compare) -> bool:
    """Whether ``test`` is a lower bound on a constant: ``(>= f 1)``, ``(< 0 f)``."""
    sides = {"left": test.left, "right": test.right}
    return any(test.op == op and isinstance(sides[side], FluentRef)
               and isinstance(sides["right" if side == "left" else "left"], Num) for op, side in _LOWER_BOUNDS)


def held_static(kb: KnowledgeBase) -> tuple[KnowledgeBase, frozenset[str]] | None:
    """A copy of ``kb`` whose operators leave the gating functions unchanged, with their
    names; None when there are none (the projection would be the model itself)."""
    static = gating_functions(kb)
    if not static:
        return None
    projected = kb.snapshot()
    for name, op in kb.operators.items():
        effects = _without(op.effects, static)
        if effects != op.effects:
            projected.operators[name] = replace(op, effects=effects)
    return projected, static


def _without(effects: tuple, static: frozenset[str]) -> tuple:
    kept = []
    for effect in effects:
        if isinstance(effect, NumericEffect) and effect.fluent.fluent.lower() in static:
            continue
        if isinstance(effect, (When, ForallEffect)):
            effect = replace(effect, effects=_without(effect.effects, static))
            if not effect.effects:
                continue
        kept.append(effect)
    return tuple(kept)
