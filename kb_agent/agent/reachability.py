"""What the planner cannot reach: a relaxed reachability over the KB's producers and consumers.

When no plan exists, the diagnosis names the goal facts no enabled operator can make true
from the current state, and the *roots*: facts some operator on the way to them needs that
no enabled operator produces at all (a role that moved to an entity the KB does not know,
an item whose only source is gone). The relaxation ignores deletes and reads a count as
reachable up (or down) once some reachable operator increases (or decreases) it, so what it
calls unreachable is unreachable for the real planner too.
"""

from __future__ import annotations

import itertools

import networkx as nx

from kb_agent.kb import (
    Atom, Compare, FluentRef, KnowledgeBase, Num, NumericEffect, Operator, State, conjuncts, holds,
)
from kb_agent.kb.effects import Add

MAX_GROUNDINGS = 20_000  # ground operators considered; more is a domain this check is not for


def _groundings(kb: KnowledgeBase, op: Operator):
    universe = kb.universe()
    domains = [universe.get(type_, ()) for _, type_ in op.params]
    for args in itertools.islice(itertools.product(*domains), MAX_GROUNDINGS):
        binding = op.binding(args)
        yield (op.name, args), [p.bind(binding) for p in conjuncts(op.precondition)], \
            [e.bind(binding) for e in op.effects]


def _fact(part) -> str | None:
    """The node a precondition part stands for (atoms and count bounds; others are relaxed away)."""
    if isinstance(part, Atom):
        return str(part)
    if isinstance(part, Compare) and isinstance(part.left, FluentRef) and isinstance(part.right, Num):
        return f"{part.left} {'up' if part.op in ('>=', '>', '=') else 'down'}"
    return None


def producer_graph(kb: KnowledgeBase, state: State) -> tuple[nx.DiGraph, set[str]]:
    """The graph fact -> ground operator (needs) and ground operator -> fact (gives), and the
    facts reachable from ``state`` in the relaxation."""
    graph = nx.DiGraph()
    ground = []
    for op in kb.enabled_operators():
        for key, pre, effects in _groundings(kb, op):
            needs = {_fact(p): p for p in pre if _fact(p) is not None}
            gives = {str(e.atom) for e in effects if isinstance(e, Add)}
            gives |= {f"{e.fluent} {'up' if e.op in ('increase', 'assign') else 'down'}"
                      for e in effects if isinstance(e, NumericEffect)}
            ground.append((key, needs, gives))
            graph.add_edges_from((fact, key) for fact in needs)
            graph.add_edges_from((key, fact) for fact in gives)
    reached = {str(a) for a in state.atoms}
    changed = True
    while changed:
        changed = False
        for key, needs, gives in ground:
            if gives <= reached:
                continue
            if all(f in reached or holds(p, state) for f, p in needs.items()):
                reached |= gives
                changed = True
    return graph, reached


def unreachable(kb: KnowledgeBase, state: State) -> tuple[list[str], list[str]]:
    """(goal facts the relaxation cannot reach, the root facts blocking them)."""
    graph, reached = producer_graph(kb, state)
    goals = [(f, p) for p in conjuncts(kb.task.goal) if (f := _fact(p)) is not None]
    missing = [f for f, p in goals if f not in reached and not holds(p, state)]
    roots: set[str] = set()
    for fact in missing:
        if fact not in graph:
            roots.add(fact)
            continue
        for node in nx.ancestors(graph, fact) | {fact}:
            if isinstance(node, str) and node not in reached and not any(True for _ in graph.predecessors(node)):
                roots.add(node)
    return missing, sorted(roots)
