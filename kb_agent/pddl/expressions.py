"""Conditions, effects and numeric expressions from s-expressions, checked against the KB.

Names are resolved by a :class:`~kb_agent.pddl.scope.Scope`, which refuses undefined
predicates, fluents, types, objects and variables, and wrong arities, each with the
position of the offending token.
"""

from __future__ import annotations

import math
import re

from kb_agent.kb import (
    Add, And, Arith, Atom, Compare, Delete, Effect, Equals, FluentRef, ForallEffect, Formula, Imply, Not, Num,
    NumericEffect, Or, Quantified, When,
)
from kb_agent.kb.formulas import NumExpr
from kb_agent.pddl.scope import Scope, parse_params
from kb_agent.pddl.sexpr import SExpr, SList, Token

COMPARISONS = ("<", "<=", "=", ">=", ">")
ARITHMETIC = ("+", "-", "*", "/")
NUMERIC_EFFECTS = ("increase", "decrease", "assign", "scale-up", "scale-down")


def parse_term(scope: Scope, node: SExpr) -> str:
    return scope.term(node)


def _list(scope: Scope, node: SExpr, what: str) -> SList:
    if not isinstance(node, SList) or not node.items:
        raise scope.src.error(f"expected {what}", node)
    return node


def _quantified_scope(scope: Scope, node: SList) -> tuple[Scope, tuple[tuple[str, str], ...]]:
    if len(node.items) != 3:
        raise scope.src.error(f"expected ({node.head()} (?x - type ...) BODY)", node)
    params = parse_params(scope, node.items[1])
    inner = scope.with_variables({v.lower(): v for v, _ in params}, dict(params))
    return inner, params


def parse_formula(scope: Scope, node: SExpr) -> Formula:
    """A goal description: atoms, comparisons, and/or/not/imply/exists/forall, (= a b)."""
    node = _list(scope, node, "a condition such as (pred ?x) or (>= (f ?x) 1)")
    head = node.head()
    rest = node.items[1:]
    if head == "and":
        return And(tuple(parse_formula(scope, p) for p in rest))
    if head == "or":
        return Or(tuple(parse_formula(scope, p) for p in rest))
    if head == "not":
        if len(rest) != 1:
            raise scope.src.error("expected (not CONDITION)", node)
        return Not(parse_formula(scope, rest[0]))
    if head == "imply":
        if len(rest) != 2:
            raise scope.src.error("expected (imply CONDITION CONDITION)", node)
        return Imply(parse_formula(scope, rest[0]), parse_formula(scope, rest[1]))
    if head in ("exists", "forall"):
        inner, params = _quantified_scope(scope, node)
        return Quantified(head, params, parse_formula(inner, node.items[2]))
    if head in COMPARISONS:
        return _comparison(scope, node, head, rest)
    return _atom(scope, node)


def _comparison(scope: Scope, node: SList, op: str, rest: list) -> Formula:
    if len(rest) != 2:
        raise scope.src.error(f"expected ({op} EXPRESSION EXPRESSION)", node)
    if op == "=" and all(isinstance(x, Token) and not _is_number(x.text) for x in rest):
        return Equals(scope.term(rest[0]), scope.term(rest[1]))
    return Compare(op, parse_num_expr(scope, rest[0]), parse_num_expr(scope, rest[1]))


_WRONG_KIND = {
    "predicate": "{name!r} is a numeric fluent, not a predicate; compare it, e.g. (>= ({name} ...) 1)",
    "fluent": "{name!r} is a predicate, not a numeric function",
}


def _applied(scope: Scope, node: SList, kind: str) -> tuple[str, tuple[str, ...]]:
    """The defined name and arguments of ``(symbol args...)``, which must be of ``kind``."""
    head = node.items[0]
    if not isinstance(head, Token):
        raise scope.src.error(f"expected a {kind} name, found a list", head)
    found = scope.symbol(head)
    if found is None:
        raise scope.src.error(f"undefined {'predicate' if kind == 'predicate' else 'function'} {head.text!r}", head)
    if found[0] != kind:
        raise scope.src.error(_WRONG_KIND[kind].format(name=found[1]), head)
    return found[1], scope.args_for(node, kind, found[1])


def _atom(scope: Scope, node: SList) -> Atom:
    return Atom(*_applied(scope, node, "predicate"))


# A PDDL number: decimal digits, a sign, a fraction, an exponent (what the writer writes for
# very small or large values). Not Python's float syntax: no nan, inf or 1_000.
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", re.ASCII)


def _is_number(text: str) -> bool:
    return _NUMBER.fullmatch(text) is not None


def parse_number(text: str) -> int | float:
    """The value of a token ``_is_number`` accepts, which may not be finite (``1e309``)."""
    try:
        return int(text)
    except ValueError:  # a fraction, an exponent, or more digits than int() reads
        return float(text)


def _number(scope: Scope, token: Token) -> Num:
    """A number token's value; one that is not finite as a float (what every engine computes in)
    is refused here, where it is written."""
    value = parse_number(token.text)
    try:
        finite = math.isfinite(value)
    except OverflowError:  # an int beyond any float
        finite = False
    if not finite:
        raise scope.src.error(f"number {token.text} is out of range (not finite as a 64-bit float)", token)
    return Num(value)


def _not_a_number(text: str) -> str:
    try:
        float(text)
    except ValueError:
        return f"expected a number or (fluent ...), found {text!r}"
    return f"{text!r} is not a PDDL number (a finite decimal such as 3 or -2.5)"


def parse_num_expr(scope: Scope, node: SExpr) -> NumExpr:
    """A number, a fluent (f ?x), or arithmetic over them."""
    if isinstance(node, Token):
        if _is_number(node.text):
            return _number(scope, node)
        raise scope.src.error(_not_a_number(node.text), node)
    node = _list(scope, node, "a numeric expression")
    head = node.head()
    if head in ARITHMETIC and not scope.symbol(node.items[0]):
        args = tuple(parse_num_expr(scope, a) for a in node.items[1:])
        if not args or (len(args) == 1 and head != "-"):
            raise scope.src.error(f"expected ({head} EXPRESSION EXPRESSION)", node)
        return Arith(head, args)
    return FluentRef(*_applied(scope, node, "fluent"))


def applied_functions(node: SExpr) -> list[Token]:
    """The function symbols a numeric expression applies, whether declared or not:
    [total-cost, f] for ``(+ (total-cost) (f a))``."""
    if not isinstance(node, SList) or not node.items or not isinstance(node.items[0], Token):
        return []
    if node.head() in ARITHMETIC:
        return [name for arg in node.items[1:] for name in applied_functions(arg)]
    return [node.items[0]]


def parse_effect(scope: Scope, node: SExpr) -> tuple[Effect, ...]:
    """An effect as a flat tuple: adds, deletes, numeric updates, when, forall."""
    node = _list(scope, node, "an effect")
    head = node.head()
    rest = node.items[1:]
    if head == "and":
        return tuple(e for part in rest for e in parse_effect(scope, part))
    if head == "not":
        if len(rest) != 1:
            raise scope.src.error("expected (not ATOM)", node)
        return (Delete(_atom(scope, _list(scope, rest[0], "an atom"))),)
    if head in NUMERIC_EFFECTS:
        if len(rest) != 2:
            raise scope.src.error(f"expected ({head} (FLUENT ARGS) EXPRESSION)", node)
        target = parse_num_expr(scope, rest[0])
        if not isinstance(target, FluentRef):
            raise scope.src.error(f"{head} needs a fluent to change", rest[0])
        return (NumericEffect(head, target, parse_num_expr(scope, rest[1])),)
    if head == "when":
        if len(rest) != 2:
            raise scope.src.error("expected (when CONDITION EFFECT)", node)
        return (When(parse_formula(scope, rest[0]), parse_effect(scope, rest[1])),)
    if head == "forall":
        inner, params = _quantified_scope(scope, node)
        return (ForallEffect(params, parse_effect(inner, node.items[2])),)
    return (Add(_atom(scope, node)),)
