"""Write a KnowledgeBase as PDDL domain + problem text: a pure formatter.

The output is what UP and ENHSP read back, and what :func:`kb_agent.pddl.read` reads back
to an equal KnowledgeBase. Disabled operators are kept as ``;;|`` comment lines, and KB
facts PDDL cannot say (provenance, slots, operator meta) as ``;;@`` lines.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from kb_agent.kb import KnowledgeBase, Operator, State
from kb_agent.kb.effects import format_effects
from kb_agent.kb.formulas import TRUE, format_number
from kb_agent.pddl.annotations import format_annotations

INDENT = "  "


def _typed(pairs) -> str:
    """A typed list, grouping runs of one type: ``a b - t c - object``. An all-object list is
    written untyped; otherwise every run carries its type, so no run borrows the next one's."""
    pairs = list(pairs)
    if all(type_ == "object" for _, type_ in pairs):
        return " ".join(name for name, _ in pairs)
    runs: list[tuple[str, list[str]]] = []
    for name, type_ in pairs:
        if runs and runs[-1][0] == type_:
            runs[-1][1].append(name)
        else:
            runs.append((type_, [name]))
    return " ".join(f"{' '.join(names)} - {type_}" for type_, names in runs)


def _typed_params(params) -> str:
    return " ".join(f"{name} - {type_}" for name, type_ in params)


def format_operator(op: Operator, indent: str = INDENT) -> str:
    lines = [f"{indent}(:action {op.name}", f"{indent}  :parameters ({_typed_params(op.params)})"]
    if op.precondition != TRUE:
        lines.append(f"{indent}  :precondition {op.precondition}")
    lines.append(f"{indent}  :effect {format_effects(op.effects)})")
    return "\n".join(lines)


def format_domain(kb: KnowledgeBase) -> str:
    """The domain as PDDL text."""
    out = [*format_annotations(kb, objects=False), f"(define (domain {kb.domain})"]
    if kb.requirements:
        out.append(f"{INDENT}(:requirements {' '.join(kb.requirements)})")
    if kb.types:
        out.append(f"{INDENT}(:types {_typed((t.name, t.parent) for t in kb.types.values())})")
    constants = [(e.name, e.type) for e in kb.entities.values() if e.constant]
    if constants:
        out.append(f"{INDENT}(:constants {_typed(constants)})")
    if kb.predicates:
        decls = " ".join(f"({' '.join([p.name, _typed_params(p.params)]).strip()})" for p in kb.predicates.values())
        out.append(f"{INDENT}(:predicates {decls})")
    if kb.fluents:
        decls = " ".join(f"({' '.join([f.name, _typed_params(f.params)]).strip()})" for f in kb.fluents.values())
        out.append(f"{INDENT}(:functions {decls})")
    for section in kb.raw_sections:
        out.append(INDENT + section.text)
    for op in kb.operators.values():
        text = format_operator(op)
        if not op.enabled:
            text = "\n".join(f"{INDENT};;| {line.strip()}" for line in text.splitlines())
        out.append(text)
    out.append(")")
    return "\n".join(out) + "\n"


def format_problem(kb: KnowledgeBase, init: State | None = None, metric: bool = True) -> str:
    """The task (objects, initial state, goal, metric) as PDDL problem text; from ``init``
    instead of the task's initial state when given, and without the metric when ``metric``
    is false (the planner leaves out one UP cannot read)."""
    task = kb.task if init is None else replace(kb.task, init=init)
    out = [*format_annotations(kb, objects=True), f"(define (problem {kb.problem})",
           f"{INDENT}(:domain {kb.domain})"]
    objects = [(e.name, e.type) for e in kb.entities.values() if not e.constant]
    if objects:
        out.append(f"{INDENT}(:objects {_typed(objects)})")
    facts = sorted(str(a) for a in task.init.atoms)
    values = sorted(f"(= {ref} {format_number(v)})" for ref, v in task.init.values.items())
    out.append(f"{INDENT}(:init")
    out += [f"{INDENT * 2}{fact}" for fact in facts + values]
    out[-1] += ")"
    out.append(f"{INDENT}(:goal {task.goal})")
    if metric and task.metric is not None:
        out.append(f"{INDENT}(:metric {task.metric.direction} {task.metric.expression})")
    out.append(")")
    return "\n".join(out) + "\n"


def write(kb: KnowledgeBase, directory: str | Path) -> tuple[Path, Path]:
    """Write ``domain.pddl`` and ``problem.pddl`` into a directory; returns both paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    domain, problem = directory / "domain.pddl", directory / "problem.pddl"
    domain.write_text(format_domain(kb), encoding="utf-8")
    problem.write_text(format_problem(kb), encoding="utf-8")
    return domain, problem
