"""Effects of PDDL operators as small frozen nested values, and a walk over any of the KB's
formulas, expressions and effects.

Effects bind variables like formulas do (:mod:`kb_agent.kb.formulas`); :func:`walk` visits
every node of a formula, numeric expression or effect.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Union

from kb_agent.kb.formulas import (
    And, Arith, Atom, Binding, Compare, FluentRef, Formula, Imply, Not, NumExpr, Or, Quantified, format_params,
)


# --- effects ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Add:
    atom: Atom

    def bind(self, binding: Binding) -> Add:
        return Add(self.atom.bind(binding))

    def __str__(self) -> str:
        return str(self.atom)


@dataclass(frozen=True)
class Delete:
    atom: Atom

    def bind(self, binding: Binding) -> Delete:
        return Delete(self.atom.bind(binding))

    def __str__(self) -> str:
        return f"(not {self.atom})"


@dataclass(frozen=True)
class NumericEffect:
    """``(increase f e)``, ``decrease``, ``assign``, ``scale-up``, ``scale-down``."""

    op: str
    fluent: FluentRef
    value: NumExpr

    def bind(self, binding: Binding) -> NumericEffect:
        return NumericEffect(self.op, self.fluent.bind(binding), self.value.bind(binding))

    def __str__(self) -> str:
        return f"({self.op} {self.fluent} {self.value})"


@dataclass(frozen=True)
class When:
    """A conditional effect."""

    condition: Formula
    effects: tuple[Effect, ...]

    def bind(self, binding: Binding) -> When:
        return When(self.condition.bind(binding), tuple(e.bind(binding) for e in self.effects))

    def __str__(self) -> str:
        return f"(when {self.condition} {format_effects(self.effects)})"


@dataclass(frozen=True)
class ForallEffect:
    params: tuple[tuple[str, str], ...]
    effects: tuple[Effect, ...]

    def bind(self, binding: Binding) -> ForallEffect:
        inner = {k: v for k, v in binding.items() if k not in dict(self.params)}
        return ForallEffect(self.params, tuple(e.bind(inner) for e in self.effects))

    def __str__(self) -> str:
        return f"(forall ({format_params(self.params)}) {format_effects(self.effects)})"


Effect = Union[Add, Delete, NumericEffect, When, ForallEffect]


def format_effects(effects: tuple[Effect, ...]) -> str:
    if len(effects) == 1:
        return str(effects[0])
    return "(and " + " ".join(map(str, effects)) + ")" if effects else "(and)"


# --- walking nested formulas, expressions and effects ---------------------------------


def walk(node) -> Iterator[object]:
    """Every node of a formula, expression or effect (its parts, nested), the node itself first."""
    yield node
    children: tuple = ()
    if isinstance(node, (And, Or)):
        children = node.parts
    elif isinstance(node, Not):
        children = (node.body,)
    elif isinstance(node, Imply):
        children = (node.condition, node.consequence)
    elif isinstance(node, Quantified):
        children = (node.body,)
    elif isinstance(node, Compare):
        children = (node.left, node.right)
    elif isinstance(node, Arith):
        children = node.args
    elif isinstance(node, (Add, Delete)):
        children = (node.atom,)
    elif isinstance(node, NumericEffect):
        children = (node.fluent, node.value)
    elif isinstance(node, When):
        children = (node.condition, *node.effects)
    elif isinstance(node, ForallEffect):
        children = node.effects
    for child in children:
        yield from walk(child)
