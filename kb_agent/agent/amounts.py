"""Amount experiments: the refused step tried again carrying more of what it consumes.

A novelty may raise how much of an ingredient an action takes. The world then refuses the
operator where the KB's precondition holds, and nothing new is there to face or hold: one
hypothesis the KB can state is that the amounts are wrong. The experiment's context is the
failed grounding's precondition with every lower bound on a count its effects lower raised,
reached with the planner (the KB's own operators gather the ingredients); there the action is
tried once. If it works, the outcome shows the true amounts (a count that fell by 8 was at
least 8), and the action models learn them from that one transition.

How much more is a search, not a factor. Every count is raised by the same ``d`` units over
the KB's bound (any one of them, or several, may be short: a requirement of 3 where 1 was
written, beside others unchanged). ``d`` doubles (1, 2, 4, ...) while the world refuses in a
context the planner reached, until a context is out of reach (no plan: the world cannot supply
that much, as far as the KB knows) or ``d`` passes twice the most of every raised count seen
before the impasse (the world had not been seen to supply more: a source never used up would
let the doubling walk on without end, each context reached); then ``d`` is bisected between
the largest refused and the smallest out of reach. A search ends when the action works, when
no ``d`` is left between the two, or at the impasse's end. So a requirement ``r`` where the
KB says ``k`` is found in about ``log2(r - k) + 1`` experiments, and an amount the world cannot supply costs plans,
not env steps.

The refused steps are the failed one (any operator carried out by one env action, parameters
bound as in the failed step) and each role experiment the world refused (the KB's operator
with a new entity in a gone one's place may need more too). Nothing here knows any item's
name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from kb_agent.agent.sources import Impasse, ProbeOutcome, Refusal
from kb_agent.kb import And, Compare, FluentRef, Formula, KnowledgeBase, Num, NumericEffect, conjuncts


@dataclass(frozen=True)
class AmountProbe:
    """Try the refused step where each count it lowers is ``step`` more than the KB says."""

    refusal: Refusal
    step: int
    context: Formula

    @property
    def action(self) -> str:
        return self.refusal.action

    def __str__(self) -> str:
        return (f"{self.action} carrying {self.step} more of each thing {self.refusal.operator} consumes "
                "(does it need more?)")

    def refused_step(self) -> None:
        return None  # its own search takes the answer (observe)


def bases(kb: KnowledgeBase, refusal: Refusal) -> dict[FluentRef, int]:
    """The counts the refused grounding's effects lower and its precondition bounds below,
    with the bound."""
    op = kb.operators[refusal.operator]
    binding = op.binding(refusal.args)
    lowered = {e.fluent.bind(binding) for e in op.effects if isinstance(e, NumericEffect) and e.op == "decrease"}
    return {part.left: math.ceil(part.right.value) for part in conjuncts(refusal.precondition)
            if isinstance(part, Compare) and part.op == ">=" and part.left in lowered and isinstance(part.right, Num)
            and part.right.value > 0}


def raised(precondition: Formula, base: dict[FluentRef, int], step: int) -> Formula:
    """``precondition`` with each count of ``base`` at least ``step`` more."""
    return And(tuple(Compare(">=", part.left, Num(base[part.left] + step))
                     if isinstance(part, Compare) and part.op == ">=" and part.left in base else part
                     for part in conjuncts(precondition)))


class Search:
    """One refused step's search (see the module docstring)."""

    def __init__(self) -> None:
        self.refused = 0  # the largest step tried where the world refused
        self.beyond: int | None = None  # the smallest step whose context was out of reach
        self.done = False  # the action worked: the models know the amounts now
        self.detoured: set[int] = set()  # steps whose way there surprised once

    def next_step(self, most: float = math.inf) -> int | None:
        """The next ``d`` to try (None: the search is over); past ``most``, the largest ``d``
        the world's supply bears out, a context counts as out of reach."""
        if self.done:
            return None
        beyond = self.beyond
        if beyond is None and 2 * self.refused > most:
            beyond = int(most) + 1
        if beyond is None:
            return max(1, 2 * self.refused)
        middle = (self.refused + beyond) // 2
        return middle if middle > self.refused else None

    def observe(self, step: int, outcome: ProbeOutcome) -> None:
        if not outcome.reached and outcome.planned and step not in self.detoured:
            self.detoured.add(step)  # surprised on the way: the same step once more
        elif not outcome.reached:
            self.beyond = step if self.beyond is None else min(self.beyond, step)
        elif outcome.effect:
            self.done = True
        else:
            self.refused = max(self.refused, step)


class AmountSource:
    """The amount searches on the steps refused at an impasse, one per step, per impasse."""

    kind, lifelong = "amount", False

    def __init__(self) -> None:
        self.searches: dict[Refusal, Search] = {}

    def candidates(self, impasse: Impasse) -> list[AmountProbe]:
        probes = []
        for refusal in impasse.refused:
            base = bases(impasse.kb, refusal) if refusal.operator in impasse.kb.operators else {}
            # one doubling past the most of any raised count seen before the impasse: a world
            # that supplies without end (a source never used up) puts no context out of reach
            most = 2 * max((impasse.most(ref) for ref in base), default=math.inf)
            step = self.searches.setdefault(refusal, Search()).next_step(max(most, 1))
            if base and step is not None:
                probes.append(AmountProbe(refusal, step, raised(refusal.precondition, base, step)))
        return probes

    def observe(self, probe: AmountProbe, outcome: ProbeOutcome) -> None:
        self.searches[probe.refusal].observe(probe.step, outcome)


__all__ = ["AmountProbe", "AmountSource", "Search", "bases", "raised"]
