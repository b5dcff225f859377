"""Conditions and numeric expressions of PDDL, as small frozen nested values (effects: :mod:`kb_agent.kb.effects`).

Arguments are plain strings: a name starting with ``?`` is a variable, anything else an
entity. Every node can substitute variables (``bind``) and list the variables it leaves
free, so operators, goals and learned preconditions share one representation. Numbers are
kept as written: ``5`` stays an ``int`` (UP reads every function as real; the KB does not).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Union

Number = Union[int, float]
Binding = Mapping[str, str]


def _bind_args(args: tuple[str, ...], binding: Binding) -> tuple[str, ...]:
    return tuple(binding.get(a, a) for a in args)


def is_var(name: str) -> bool:
    return name.startswith("?")


# --- numeric expressions -------------------------------------------------------------


@dataclass(frozen=True)
class Num:
    """A numeric constant."""

    value: Number

    def bind(self, binding: Binding) -> Num:
        return self

    def __str__(self) -> str:
        return format_number(self.value)


@dataclass(frozen=True)
class FluentRef:
    """A numeric fluent applied to arguments, e.g. ``(inventory X)``."""

    fluent: str
    args: tuple[str, ...] = ()

    def bind(self, binding: Binding) -> FluentRef:
        return FluentRef(self.fluent, _bind_args(self.args, binding))

    def __str__(self) -> str:
        return "(" + " ".join((self.fluent, *self.args)) + ")"


@dataclass(frozen=True)
class Arith:
    """An arithmetic expression: ``op`` is one of + - * /; unary minus has one argument."""

    op: str
    args: tuple[NumExpr, ...]

    def bind(self, binding: Binding) -> Arith:
        return Arith(self.op, tuple(a.bind(binding) for a in self.args))

    def __str__(self) -> str:
        return "(" + " ".join((self.op, *map(str, self.args))) + ")"


NumExpr = Union[Num, FluentRef, Arith]


def format_number(value: Number) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value)) if abs(value) < 1e15 else repr(value)
    return str(value)


# --- conditions ----------------------------------------------------------------------


@dataclass(frozen=True)
class Atom:
    """A predicate applied to arguments, e.g. ``(facing X)``."""

    predicate: str
    args: tuple[str, ...] = ()

    def bind(self, binding: Binding) -> Atom:
        return Atom(self.predicate, _bind_args(self.args, binding))

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"


@dataclass(frozen=True)
class Equals:
    """Equality of two entities, ``(= ?a ?b)``."""

    left: str
    right: str

    def bind(self, binding: Binding) -> Equals:
        return Equals(binding.get(self.left, self.left), binding.get(self.right, self.right))

    def __str__(self) -> str:
        return f"(= {self.left} {self.right})"


@dataclass(frozen=True)
class Compare:
    """A numeric comparison: ``op`` is one of < <= = >= >."""

    op: str
    left: NumExpr
    right: NumExpr

    def bind(self, binding: Binding) -> Compare:
        return Compare(self.op, self.left.bind(binding), self.right.bind(binding))

    def __str__(self) -> str:
        return f"({self.op} {self.left} {self.right})"


@dataclass(frozen=True)
class Not:
    body: Formula

    def bind(self, binding: Binding) -> Not:
        return Not(self.body.bind(binding))

    def __str__(self) -> str:
        return f"(not {self.body})"


@dataclass(frozen=True)
class And:
    parts: tuple[Formula, ...]

    def bind(self, binding: Binding) -> And:
        return And(tuple(p.bind(binding) for p in self.parts))

    def __str__(self) -> str:
        return "(and " + " ".join(map(str, self.parts)) + ")" if self.parts else "(and)"


@dataclass(frozen=True)
class Or:
    parts: tuple[Formula, ...]

    def bind(self, binding: Binding) -> Or:
        return Or(tuple(p.bind(binding) for p in self.parts))

    def __str__(self) -> str:
        return "(or " + " ".join(map(str, self.parts)) + ")"


@dataclass(frozen=True)
class Imply:
    condition: Formula
    consequence: Formula

    def bind(self, binding: Binding) -> Imply:
        return Imply(self.condition.bind(binding), self.consequence.bind(binding))

    def __str__(self) -> str:
        return f"(imply {self.condition} {self.consequence})"


@dataclass(frozen=True)
class Quantified:
    """``exists`` or ``forall`` over typed variables."""

    quantifier: str  # "exists" | "forall"
    params: tuple[tuple[str, str], ...]  # (variable, type)
    body: Formula

    def bind(self, binding: Binding) -> Quantified:
        inner = {k: v for k, v in binding.items() if k not in dict(self.params)}
        return Quantified(self.quantifier, self.params, self.body.bind(inner))

    def __str__(self) -> str:
        return f"({self.quantifier} ({format_params(self.params)}) {self.body})"


Formula = Union[Atom, Equals, Compare, Not, And, Or, Imply, Quantified]


def format_params(params: tuple[tuple[str, str], ...]) -> str:
    return " ".join(f"{name} - {type_}" for name, type_ in params)


def conjuncts(formula: Formula) -> tuple[Formula, ...]:
    """The parts of a conjunction (a lone formula is its own only part)."""
    return formula.parts if isinstance(formula, And) else (formula,)


TRUE = And(())
