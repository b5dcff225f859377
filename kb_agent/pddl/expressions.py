"""Conditions, effects and numeric expressions from s-expressions, checked against the KB.

A :class:`Scope` resolves names case-insensitively to their defined spelling and refuses
undefined predicates, fluents, types, objects and variables, and wrong arities, each with
the position of the offending token.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kb_agent.kb import (
    Add, And, Arith, Atom, Compare, Delete, Effect, Entity, EntityType, Equals, FluentRef, ForallEffect,
    Formula, Imply, KnowledgeBase, Not, Num, NumericEffect, Or, Quantified, When,
)
from kb_agent.kb.formulas import NumExpr
from kb_agent.pddl.sexpr import SExpr, SList, Source, Token

COMPARISONS = ("<", "<=", "=", ">=", ">")
ARITHMETIC = ("+", "-", "*", "/")
NUMERIC_EFFECTS = ("increase", "decrease", "assign", "scale-up", "scale-down")


@dataclass
class Scope:
    """What names mean at one place in a PDDL file."""

    src: Source
    kb: KnowledgeBase
    variables: dict[str, str] = field(default_factory=dict)  # lowercase -> as declared
    var_types: dict[str, str] = field(default_factory=dict)

    def with_variables(self, variables: dict[str, str], var_types: dict[str, str]) -> Scope:
        return Scope(self.src, self.kb, {**self.variables, **variables}, {**self.var_types, **var_types})

    # --- definitions ---------------------------------------------------------------

    def define_types(self, pairs: list[tuple[Token, str]]) -> None:
        """Create declared types in parent-first order (a parent may be declared later)."""
        parent_of: dict[str, str] = {}
        for token, parent in pairs:
            if token.lower in parent_of or token.lower in {t.lower() for t in self.kb.types}:
                raise self.src.error(f"type {token.text!r} is declared twice", token)
            parent_of[token.lower] = parent
        spelled = {t.lower: t.text for t, _ in pairs}
        for parent in set(parent_of.values()):
            if parent.lower() != "object" and parent.lower() not in parent_of \
                    and self.type_name(parent) is None:
                parent_of[parent.lower()], spelled[parent.lower()] = "object", parent
        done: set[str] = set()
        for name in parent_of:
            self._define_type_chain(name, parent_of, spelled, done, [])

    def _define_type_chain(self, name, parent_of, spelled, done, path) -> None:
        if name in done or name == "object":
            return
        if name in path:
            raise self.src.error(f"type cycle: {' - '.join(path + [name])}")
        parent = parent_of[name].lower()
        if parent in parent_of:
            self._define_type_chain(parent, parent_of, spelled, done, path + [name])
        self.kb.add_type(EntityType(spelled[name], self.type_name(parent) or "object"))
        done.add(name)

    def define_entity(self, token: Token, type_: str, constant: bool) -> None:
        if self.entity_name(token.text) is not None:
            raise self.src.error(f"object {token.text!r} is declared twice", token)
        self.kb.add_entity(Entity(token.text, type_, constant=constant))

    # --- lookups -------------------------------------------------------------------

    def type_name(self, name: str) -> str | None:
        if name.lower() == "object":
            return "object"
        return next((t for t in self.kb.types if t.lower() == name.lower()), None)

    def entity_name(self, name: str) -> str | None:
        return next((e for e in self.kb.entities if e.lower() == name.lower()), None)

    def type_ref(self, node: SExpr) -> str:
        token = self._token(node, "a type name")
        name = self.type_name(token.text)
        if name is None:
            raise self.src.error(f"undefined type {token.text!r}", token)
        return name

    def symbol(self, token: Token) -> tuple[str, str] | None:
        """('predicate' | 'fluent', defined name) for a symbol, or None if undefined."""
        for kind, table in (("predicate", self.kb.predicates), ("fluent", self.kb.fluents)):
            for name in table:
                if name.lower() == token.lower:
                    return kind, name
        return None

    def term(self, node: SExpr) -> str:
        token = self._token(node, "an object or ?variable")
        if token.text.startswith("?"):
            if token.lower not in self.variables:
                raise self.src.error(f"undefined variable {token.text}", token)
            return self.variables[token.lower]
        name = self.entity_name(token.text)
        if name is None:
            raise self.src.error(f"undefined object {token.text!r}", token)
        return name

    def _token(self, node: SExpr, what: str) -> Token:
        if not isinstance(node, Token):
            raise self.src.error(f"expected {what}, found a list", node)
        return node

    def args_for(self, node: SList, kind: str, name: str) -> tuple[str, ...]:
        table = self.kb.predicates if kind == "predicate" else self.kb.fluents
        args = tuple(self.term(a) for a in node.items[1:])
        if len(args) != table[name].arity:
            raise self.src.error(f"{kind} {name!r} takes {table[name].arity} argument(s), got {len(args)}", node)
        return args


def token(src: Source, node: SExpr, what: str) -> Token:
    if not isinstance(node, Token):
        raise src.error(f"expected {what}, found a list", node)
    return node


def _unglued(items: list) -> list:
    """The items with each glued type marker ``-t`` split into ``-`` and ``t``.

    IPC 2023 domains write ``?x -object``; UP's reader and ENHSP read that as ``?x - object``
    (a name cannot start with '-'). Only typed lists are unglued: in numeric expressions
    ``-5`` stays a number.
    """
    out = []
    for item in items:
        if isinstance(item, Token) and len(item.text) > 1 and item.text[0] == "-":
            out += [Token("-", item.line, item.column), Token(item.text[1:], item.line, item.column + 1)]
        else:
            out.append(item)
    return out


def typed_list(scope: Scope, items: list, what: str, variables: bool = False) -> list[tuple[Token, str]]:
    """``a b - t c`` (or ``a b -t c``) as [(a, t), (b, t), (c, object)]. Types are resolved,
    except in the :types section itself (``what == "type"``), where parents may be declared later."""
    result: list[tuple[Token, str]] = []
    pending: list[Token] = []
    items = _unglued(items)
    i = 0
    while i < len(items):
        item = token(scope.src, items[i], f"a {what} name")
        if item.text == "-":
            if i + 1 >= len(items):
                raise scope.src.error("expected a type after '-'", item)
            if isinstance(items[i + 1], SList):
                raise scope.src.error("(either ...) types are not supported", items[i + 1])
            type_ = items[i + 1].text if what == "type" else scope.type_ref(items[i + 1])
            result += [(t, type_) for t in pending]
            pending, i = [], i + 2
            continue
        if variables != item.text.startswith("?"):
            raise scope.src.error(f"expected a {what} name" + (" starting with '?'" if variables else ""), item)
        pending.append(item)
        i += 1
    return result + [(t, "object") for t in pending]


def parse_params(scope: Scope, node: SExpr) -> tuple[tuple[str, str], ...]:
    """A parameter list ``(?x - t ?y)`` as ((?x, t), (?y, object))."""
    if not isinstance(node, SList):
        raise scope.src.error("expected a parameter list (?x - type ...)", node)
    params = typed_list(scope, node.items, "parameter", variables=True)
    seen: set[str] = set()
    for var, _ in params:
        if var.lower in seen:
            raise scope.src.error(f"parameter {var.text} is declared twice", var)
        seen.add(var.lower)
    return tuple((v.text, t) for v, t in params)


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


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def parse_number(text: str) -> int | float:
    try:
        return int(text)
    except ValueError:
        return float(text)


def parse_num_expr(scope: Scope, node: SExpr) -> NumExpr:
    """A number, a fluent (f ?x), or arithmetic over them."""
    if isinstance(node, Token):
        if _is_number(node.text):
            return Num(parse_number(node.text))
        raise scope.src.error(f"expected a number or (fluent ...), found {node.text!r}", node)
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
