"""What the planner cannot reach: the diagnosis's view of the KB's relaxed reachability.

When no plan exists, the diagnosis names the goal facts no enabled operator can make true
from the current state, and the *roots*: facts that no enabled operator produces at all, met
going back from the goal through facts not reached (an operator that would give one lacks
something; a need already reached blocks nothing). Where some roots alone would let the goal
be reached, only those are named: a role that moved to an entity the KB does not know, an
item whose only source is gone. The relaxation is :mod:`kb_agent.kb.reachability`'s, so
what it calls unreachable is unreachable for the real planner too.
"""

from __future__ import annotations

from kb_agent.kb import KnowledgeBase, State, holds
from kb_agent.kb.reachability import ground_operators, missing_goals, reached


def unreachable(kb: KnowledgeBase, state: State, explain: bool = True) -> tuple[list[str], list[str]]:
    """(goal facts the relaxation cannot reach, the root facts blocking them; with ``explain``
    False, no roots: what a caller that only asks whether to plan needs)."""
    ground = ground_operators(kb) or []
    facts = reached(ground, state)
    missing = [f for f, _ in missing_goals(kb, state, facts)]
    if not explain or not missing:
        return missing, []
    makers: dict[str, list] = {}  # fact -> the ground operators that give it
    for op in ground:
        for given in op.gives:
            makers.setdefault(given, []).append(op)
    # back from each missing fact through what is not reached only: an operator that gives it
    # lacks some need, and a need already reached (or holding now) blocks nothing
    roots: set[str] = set()
    seen, todo = set(missing), list(missing)
    while todo:
        fact = todo.pop()
        if not makers.get(fact):
            roots.add(fact)
        for maker in makers.get(fact, ()):
            for need, part in maker.needs.items():
                if need not in facts and need not in seen and not holds(part, state):
                    seen.add(need)
                    todo.append(need)
    # of those, the ones that alone would let the relaxation reach the goal, where some do
    decisive = [root for root in roots
                if not missing_goals(kb, state, reached(ground, state, frozenset({root})))]
    return missing, sorted(decisive or roots)
