"""What the planner cannot reach: the diagnosis's view of the KB's relaxed reachability.

When no plan exists, the diagnosis names the goal facts no enabled operator can make true
from the current state, and the *roots*: facts some operator on the way to them needs that
no enabled operator produces at all (a role that moved to an entity the KB does not know,
an item whose only source is gone). The relaxation is :mod:`kb_agent.kb.reachability`'s, so
what it calls unreachable is unreachable for the real planner too.
"""

from __future__ import annotations

import networkx as nx

from kb_agent.kb import KnowledgeBase, State
from kb_agent.kb.reachability import ground_operators, missing_goals, reached


def unreachable(kb: KnowledgeBase, state: State) -> tuple[list[str], list[str]]:
    """(goal facts the relaxation cannot reach, the root facts blocking them)."""
    ground = ground_operators(kb) or []
    graph = nx.DiGraph()  # fact -> ground operator (needs), ground operator -> fact (gives)
    for op in ground:
        graph.add_edges_from((f, op.key) for f in op.needs)
        graph.add_edges_from((op.key, f) for f in op.gives)
    facts = reached(ground, state)
    missing = [f for f, _ in missing_goals(kb, state, facts)]
    roots: set[str] = set()
    for fact in missing:
        if fact not in graph:
            roots.add(fact)
            continue
        for node in nx.ancestors(graph, fact) | {fact}:
            if isinstance(node, str) and node not in facts and not any(True for _ in graph.predecessors(node)):
                roots.add(node)
    return missing, sorted(roots)
