"""Read a PDDL domain + problem into a KnowledgeBase, with errors that say where.

Names come back as the user wrote them (PDDL is case-insensitive, so references are
matched ignoring case and resolved to the spelling of the definition); numbers stay as
written (``5`` is an int). Sections the KB does not model (``:derived``, durative actions,
processes, events, constraints) are carried through verbatim as RawSection.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from kb_agent.errors import SourceError
from kb_agent.files import read_text
from kb_agent.kb import (
    Fluent, KnowledgeBase, Metric, Operator, Predicate, RawSection, State, Task,
)
from kb_agent.kb.requirements import KNOWN_REQUIREMENTS
from kb_agent.pddl.annotations import apply_annotations
from kb_agent.pddl.expressions import applied_functions, parse_effect, parse_formula, parse_num_expr, parse_term
from kb_agent.pddl.scope import Scope, expect_name, expect_token, parse_params, typed_list
from kb_agent.pddl.sexpr import SList, Source, Token, parse, to_text, uncomment_disabled

RAW_SECTIONS = (":derived", ":durative-action", ":process", ":event", ":constraints")
MODELED_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions", ":action")


# The largest PDDL file read. Reading is linear, but a file this size already takes a minute
# to read and is far beyond what a planner grounds; a bigger one is refused before it is read.
MAX_BYTES = 16 * 2**20


def read_file(path: str | Path) -> Source:
    """A PDDL file's text, refused if it is over ``MAX_BYTES``."""
    try:
        size = Path(path).stat().st_size
    except OSError:  # missing or unreadable: read_text says which
        size = 0
    if size > MAX_BYTES:
        raise SourceError(f"the file is {size / 2**20:.1f} MB; PDDL files of up to {MAX_BYTES // 2**20} MB "
                          "are read", file=str(path))
    return Source(read_text(path), str(path))


def read(domain: str | Path | Source, problem: str | Path | Source | None = None) -> KnowledgeBase:
    """A KnowledgeBase from a domain file (and optionally its problem file)."""
    domain_src = domain if isinstance(domain, Source) else read_file(domain)
    kb = parse_domain(domain_src)
    apply_annotations(kb, domain_src)
    if problem is not None:
        problem_src = problem if isinstance(problem, Source) else read_file(problem)
        parse_problem(problem_src, kb)
        apply_annotations(kb, problem_src)
    return kb


def _expect(src: Source, node, what: str) -> SList:
    if not isinstance(node, SList):
        raise src.error(f"expected {what}", node)
    return node


def _section(src: Source, node, what: str) -> SList:
    """``node`` as a section: a list headed by a keyword (a list there is refused where it is)."""
    section = _expect(src, node, what)
    if section.items and isinstance(section.items[0], SList):
        raise src.error(f"expected {what}, found a list where its keyword should be", section.items[0])
    return section


def _define(src: Source, kind: str) -> tuple[SList, str, list]:
    top = parse(src)
    if top.head() != "define":
        raise src.error("expected (define ...)", top)
    if len(top.items) < 2 or not isinstance(top.items[1], SList) or top.items[1].head() != kind:
        raise src.error(f"expected ({kind} NAME) after define", top.items[1] if len(top.items) > 1 else top)
    header = top.items[1]
    if len(header.items) != 2 or not isinstance(header.items[1], Token):
        raise src.error(f"expected ({kind} NAME)", header)
    return top, expect_name(src, header.items[1], kind).text, top.items[2:]


# --- domain ------------------------------------------------------------------------


def parse_domain(src: Source) -> KnowledgeBase:
    _, name, sections = _define(src, "domain")
    kb = KnowledgeBase(name)
    scope = Scope(src, kb)
    for section in sections:
        section = _section(src, section, "a domain section such as (:action ...)")
        _domain_section(src, kb, scope, section)
    disabled = uncomment_disabled(src.text)
    if disabled.strip():
        lines = {op: section.line for op, section in zip(kb.operators, (s for s in sections if s.head() == ":action"))}
        for node in parse(Source(f"(define (domain {name}) {disabled})", src.file)).items[2:]:
            op = _action(src, scope, node)
            kb.add_operator(Operator(op.name, op.params, op.precondition, op.effects, enabled=False))
            scope.define("operator", op.name)
            lines[op.name] = node.line
        kb.operators = dict(sorted(kb.operators.items(), key=lambda item: lines[item[0]]))  # file order
    return kb


def _domain_section(src: Source, kb: KnowledgeBase, scope: Scope, section: SList) -> None:
    head = section.head()
    if head == ":requirements":
        kb.declared_requirements = _requirements(src, section)
    elif head == ":types":
        scope.define_types(typed_list(scope, section.items[1:], "type"))
    elif head == ":constants":
        for name, type_ in typed_list(scope, section.items[1:], "constant"):
            scope.define_entity(name, type_, constant=True)
    elif head in (":predicates", ":functions"):
        _symbols(src, kb, scope, section, head)
    elif head == ":action":
        kb.add_operator(_action(src, scope, section))
        scope.define("operator", section.items[1].text)
    elif head in RAW_SECTIONS:
        kb.raw_sections.append(RawSection(head, src.text[section.start:section.end]))
    else:
        raise src.error(f"unknown domain section {section.items[0].text if section.items else '()'!r}; "
                        f"expected one of {', '.join(MODELED_SECTIONS + RAW_SECTIONS)}", section)


def _requirements(src: Source, section: SList) -> tuple[str, ...]:
    """The flags of a (:requirements ...) section, lowercased. An unknown flag is refused
    here, where it is written, not later inside UP on a temporary file's line."""
    flags = []
    for item in section.items[1:]:
        flag = expect_token(src, item, "a requirement flag such as :typing")
        if flag.lower not in KNOWN_REQUIREMENTS:
            close = difflib.get_close_matches(flag.lower, sorted(KNOWN_REQUIREMENTS), n=1)
            raise src.error(f"unknown requirement flag {flag.text!r}"
                            + (f"; did you mean {close[0]!r}?" if close else ""), flag)
        flags.append(flag.lower)
    return tuple(flags)


def _symbols(src: Source, kb: KnowledgeBase, scope: Scope, section: SList, head: str) -> None:
    items = section.items[1:]
    i = 0
    while i < len(items):
        decl = _expect(src, items[i], "a declaration such as (name ?x - type)")
        name = expect_name(src, decl.items[0] if decl.items else decl, head[1:-1])
        params = tuple((v.text, t) for v, t in typed_list(scope, decl.items[1:], "parameter", variables=True))
        i += 1
        if head == ":functions" and i < len(items) and isinstance(items[i], Token) and items[i].text == "-":
            kind = items[i + 1] if i + 1 < len(items) else items[i]
            if not isinstance(kind, Token) or kind.lower != "number":
                raise src.error("only numeric functions ('- number') are supported", kind)
            i += 2
        if scope.symbol(name):
            raise src.error(f"{name.text!r} is declared twice", name)
        if head == ":predicates":
            kb.add_predicate(Predicate(name.text, params))
        else:
            kb.add_fluent(Fluent(name.text, params))
        scope.define("predicate" if head == ":predicates" else "fluent", name.text)


def _action(src: Source, scope: Scope, node: SList) -> Operator:
    if len(node.items) < 2:
        raise src.error("expected (:action NAME ...)", node)
    name = expect_name(src, node.items[1], "action").text
    if name.lower() in scope.names["operator"]:
        raise src.error(f"action {name!r} is declared twice", node)
    fields: dict[str, object] = {}
    items = node.items[2:]
    for i in range(0, len(items), 2):
        key = expect_token(src, items[i], "an action field such as :precondition")
        if key.lower not in (":parameters", ":precondition", ":effect"):
            raise src.error(f"unknown action field {key.text!r}; expected :parameters, :precondition or :effect", key)
        if i + 1 >= len(items):
            raise src.error(f"{key.text} has no value", key)
        fields[key.lower] = items[i + 1]
    params = parse_params(scope, fields[":parameters"]) if ":parameters" in fields else ()
    variables = {v.lower(): v for v, _ in params}
    op_scope = scope.with_variables(variables, dict(params))
    pre = fields.get(":precondition")
    precondition = parse_formula(op_scope, pre) if pre is not None else Operator(name).precondition
    effect = fields.get(":effect")
    effects = parse_effect(op_scope, effect) if effect is not None else ()
    return Operator(name, params, precondition, effects)


# --- problem -----------------------------------------------------------------------


def parse_problem(src: Source, kb: KnowledgeBase) -> KnowledgeBase:
    """Add the problem's objects, initial state, goal and metric to ``kb``."""
    _, name, sections = _define(src, "problem")
    kb.problem = name
    scope = Scope(src, kb)
    atoms, values, goal, metric = set(), {}, None, None
    for section in sections:
        section = _section(src, section, "a problem section such as (:init ...)")
        head = section.head()
        if head == ":domain":
            _check_domain_name(src, kb, section)
        elif head == ":requirements":
            kb.declared_requirements += _requirements(src, section)
        elif head == ":objects":
            for obj, type_ in typed_list(scope, section.items[1:], "object"):
                scope.define_entity(obj, type_, constant=False)
        elif head == ":init":
            _init(src, scope, section.items[1:], atoms, values)
        elif head == ":goal":
            goal = parse_formula(scope, section.items[1]) if len(section.items) == 2 else None
            if goal is None:
                raise src.error("expected (:goal FORMULA)", section)
        elif head == ":metric":
            metric = _metric(src, scope, section)
        else:
            raise src.error(f"unknown problem section {section.items[0].text if section.items else '()'!r}; "
                            "expected :domain, :objects, :init, :goal or :metric", section)
    if goal is None:
        raise src.error("the problem has no (:goal ...)")
    kb.set_task(Task(name, State(frozenset(atoms), values), goal, metric))
    return kb


def _check_domain_name(src: Source, kb: KnowledgeBase, section: SList) -> None:
    name = expect_token(src, section.items[1] if len(section.items) > 1 else section, "a domain name")
    if name.lower != kb.domain.lower():
        raise src.error(f"problem is for domain {name.text!r}, but the domain is {kb.domain!r}", name)


def _init(src: Source, scope: Scope, items: list, atoms: set, values: dict) -> None:
    for item in items:
        item = _expect(src, item, "an initial fact such as (pred a b) or (= (f a) 3)")
        if item.head() == "=":
            if len(item.items) != 3:
                raise src.error("expected (= (FLUENT ARGS) NUMBER)", item)
            ref = parse_num_expr(scope, item.items[1])
            value = parse_num_expr(scope, item.items[2])
            if not hasattr(ref, "fluent") or not hasattr(value, "value"):
                raise src.error("expected (= (FLUENT ARGS) NUMBER) with ground arguments", item)
            if any(a.startswith("?") for a in ref.args):
                raise src.error("initial values must be ground", item)
            values[ref] = value.value
        else:
            atom = parse_formula(scope, item)
            if not hasattr(atom, "predicate") or any(a.startswith("?") for a in atom.args):
                raise src.error("expected a ground atom such as (pred a b)", item)
            atoms.add(atom)


def _metric(src: Source, scope: Scope, section: SList) -> Metric:
    """The plan metric. One over a function the domain does not declare (``(total-time)``,
    or an IPC problem's ``(total-cost)``) is kept as written and unchecked, since ENHSP plans
    such problems; the planner leaves it out of what UP is given, which refuses it."""
    if len(section.items) != 3 or not isinstance(section.items[1], Token) \
            or section.items[1].lower not in ("minimize", "maximize"):
        raise src.error("expected (:metric minimize|maximize EXPRESSION)", section)
    expr = section.items[2]
    undeclared = [name for name in applied_functions(expr) if scope.symbol(name) is None]
    text = to_text(expr) if undeclared else str(parse_num_expr(scope, expr))
    return Metric(section.items[1].lower, text)


def metric_functions(metric: Metric) -> set[str]:
    """The function names a metric applies, as written: {'total-cost'} for ``(+ (total-cost) 1)``."""
    node = parse(Source(f"(:metric {metric.expression})", "<metric>")).items[1]
    return {name.text for name in applied_functions(node)}


__all__ = ["metric_functions", "read", "read_file", "parse_domain", "parse_problem", "parse_term"]
