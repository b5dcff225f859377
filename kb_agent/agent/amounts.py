"""Amount experiments: the failed operator tried again carrying more of what it consumes.

A novelty may raise how much of an ingredient an action takes (8 sticks for a pogo stick, not
4). The world then refuses the operator where the KB's precondition holds, and nothing new is
there to face or hold: the one hypothesis left that the KB can state is that the amounts are
wrong. The experiment's context is the operator's precondition with every count it lowers
raised to ``factor`` times its threshold (2, then 4), reached with the planner (the KB's
own operators gather the ingredients); there the operator's action is tried once. If it
works, the outcome shows the true amounts (a count that fell by 8 was at least 8), and the
action models learn it from that one transition.

Only operators without parameters carried out by one env action are probed, each factor
once per impasse. Nothing here knows any item's name.
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.store import ExecutorStore
from kb_agent.kb import And, Compare, Formula, KnowledgeBase, Num, NumericEffect, conjuncts

FACTORS = (2, 4)  # how much more of each consumed item is tried, in turn


@dataclass(frozen=True)
class AmountProbe:
    """Try ``operator``'s ``action`` where each count it lowers is ``factor`` times its need."""

    operator: str
    action: str
    factor: int
    context: Formula

    def __str__(self) -> str:
        return f"{self.action} carrying {self.factor}x what {self.operator} consumes (does it need more?)"


def raised(kb: KnowledgeBase, name: str, factor: int) -> Formula | None:
    """``name``'s precondition with each lower bound on a count its effects lower multiplied
    by ``factor`` (None: it lowers no count it requires)."""
    op = kb.operators[name]
    lowered = {e.fluent for e in op.effects if isinstance(e, NumericEffect) and e.op == "decrease"}
    parts, changed = [], False
    for part in conjuncts(op.precondition):
        if (isinstance(part, Compare) and part.op == ">=" and part.left in lowered and isinstance(part.right, Num)
                and part.right.value > 0):
            part, changed = Compare(">=", part.left, Num(part.right.value * factor)), True
        parts.append(part)
    return And(tuple(parts)) if changed else None


def next_amount(kb: KnowledgeBase, store: ExecutorStore, failed: str, made: set[tuple[str, int]]) -> AmountProbe | None:
    """The next amount experiment on the failed operator not ``made`` yet (it joins ``made``)."""
    op = kb.operators.get(failed)
    executor = store.get(failed) if op is not None and not op.params else None
    actions = executor.actions(()) if executor is not None else []
    if len(actions) != 1:
        return None
    for factor in FACTORS:
        context = raised(kb, failed, factor)
        if context is not None and (failed, factor) not in made:
            made.add((failed, factor))
            return AmountProbe(failed, actions[0], factor, context)
    return None


__all__ = ["FACTORS", "AmountProbe", "next_amount", "raised"]
