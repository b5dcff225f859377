"""What names mean at one place in a PDDL file, and the typed lists that declare them.

A :class:`Scope` defines types and objects and resolves names case-insensitively to their
defined spelling, refusing what is undefined with the position of the offending token.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from kb_agent.kb import Entity, EntityType, KnowledgeBase
from kb_agent.pddl.sexpr import SExpr, SList, Source, Token


@dataclass
class Scope:
    """What names mean at one place in a PDDL file."""

    src: Source
    kb: KnowledgeBase
    variables: dict[str, str] = field(default_factory=dict)  # lowercase -> as declared
    var_types: dict[str, str] = field(default_factory=dict)
    # kind ('type', 'entity', 'predicate', 'fluent', 'operator') -> lowercase -> as defined:
    # each lookup is one dict access (a scan of the KB's table per name read made reading
    # quadratic in the number of names). Built from the KB once, then kept by the define
    # methods; shared by the scopes with_variables makes.
    names: dict[str, dict[str, str]] = field(default_factory=dict)

    def __post_init__(self):
        if not self.names:
            tables = {"type": self.kb.types, "entity": self.kb.entities, "predicate": self.kb.predicates,
                      "fluent": self.kb.fluents, "operator": self.kb.operators}
            self.names.update((kind, {name.lower(): name for name in table}) for kind, table in tables.items())

    def with_variables(self, variables: dict[str, str], var_types: dict[str, str]) -> Scope:
        return Scope(self.src, self.kb, {**self.variables, **variables}, {**self.var_types, **var_types}, self.names)

    # --- definitions ---------------------------------------------------------------

    def define_types(self, pairs: list[tuple[Token, str]]) -> None:
        """Create declared types in parent-first order (a parent may be declared later)."""
        parent_of: dict[str, str] = {}
        for token, parent in pairs:
            if token.lower in parent_of or token.lower in self.names["type"]:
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
        self.names["type"][name] = spelled[name]
        done.add(name)

    def define_entity(self, token: Token, type_: str, constant: bool) -> None:
        if self.entity_name(token.text) is not None:
            raise self.src.error(f"object {token.text!r} is declared twice", token)
        self.kb.add_entity(Entity(token.text, type_, constant=constant))
        self.names["entity"][token.lower] = token.text

    def define(self, kind: str, name: str) -> None:
        """Note that the KB now has ``name`` of ``kind`` (a 'predicate', 'fluent' or 'operator')."""
        self.names[kind][name.lower()] = name

    # --- lookups -------------------------------------------------------------------

    def type_name(self, name: str) -> str | None:
        if name.lower() == "object":
            return "object"
        return self.names["type"].get(name.lower())

    def entity_name(self, name: str) -> str | None:
        return self.names["entity"].get(name.lower())

    def type_ref(self, node: SExpr) -> str:
        token = expect_token(self.src, node, "a type name")
        name = self.type_name(token.text)
        if name is None:
            raise self.src.error(f"undefined type {token.text!r}", token)
        return name

    def symbol(self, token: Token) -> tuple[str, str] | None:
        """('predicate' | 'fluent', defined name) for a symbol, or None if undefined."""
        for kind in ("predicate", "fluent"):
            name = self.names[kind].get(token.lower)
            if name is not None:
                return kind, name
        return None

    def term(self, node: SExpr) -> str:
        token = expect_token(self.src, node, "an object or ?variable")
        if token.text.startswith("?"):
            if token.lower not in self.variables:
                raise self.src.error(f"undefined variable {token.text}", token)
            return self.variables[token.lower]
        name = self.entity_name(token.text)
        if name is None:
            raise self.src.error(f"undefined object {token.text!r}", token)
        return name

    def args_for(self, node: SList, kind: str, name: str) -> tuple[str, ...]:
        table = self.kb.predicates if kind == "predicate" else self.kb.fluents
        args = tuple(self.term(a) for a in node.items[1:])
        if len(args) != table[name].arity:
            raise self.src.error(f"{kind} {name!r} takes {table[name].arity} argument(s), got {len(args)}", node)
        return args


def expect_token(src: Source, node: SExpr, what: str) -> Token:
    """``node`` as a token, or the positioned error that a list stands where ``what`` should."""
    if not isinstance(node, Token):
        raise src.error(f"expected {what}, found a list", node)
    return node


# PDDL's names: a letter, then letters, digits, '-' and '_' (a variable is '?' and a name)
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]*", re.ASCII)


def expect_name(src: Source, node: SExpr, what: str, variable: bool = False) -> Token:
    """``node`` as a token spelled as PDDL's grammar spells a name (what a definition is
    called), or the positioned error naming it."""
    token = expect_token(src, node, f"{'an' if what[0] in 'aeiou' else 'a'} {what} name")
    if not _NAME.fullmatch(token.text[1:] if variable and token.text.startswith("?") else token.text):
        raise src.error(f"{what} {token.text!a} is not a PDDL name: a letter, then letters, digits, "
                        "'-' and '_'" + (" (after the '?')" if variable else ""), token)
    return token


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
        item = expect_token(scope.src, items[i], f"a {what} name")
        if item.text == "-":
            if i + 1 >= len(items):
                raise scope.src.error("expected a type after '-'", item)
            if isinstance(items[i + 1], SList):
                raise scope.src.error("(either ...) types are not supported", items[i + 1])
            type_ = expect_name(scope.src, items[i + 1], what).text if what == "type" else scope.type_ref(items[i + 1])
            result += [(t, type_) for t in pending]
            pending, i = [], i + 2
            continue
        if variables != item.text.startswith("?"):
            raise scope.src.error(f"expected a {what} name" + (" starting with '?'" if variables else ""), item)
        pending.append(expect_name(scope.src, item, what, variables))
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
