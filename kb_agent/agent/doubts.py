"""Doubt experiments: test a condition of a learned rule where only that condition differs.

Covering picks, among the conditions that tell an outcome apart from the others seen, the
one with most gain; with few transitions many fit, and the one chosen may be chance (an
action A gave item I only while I was carried, because the first I came before the KB had
the word). A rule with a spurious condition is safe (it contradicts nothing seen) but
may make the goal unreachable. The experiment that settles it: reach, with the planner, a
state where every other condition of the rule holds and this one does not, and take the
action. If the outcome comes anyway, the new transition is a counter-example the learner
must respect, and the condition is gone from the next rules; if not, it stays, confirmed.

Only conditions covering chose are doubted: not those the effect implies (a deleted atom
held) nor what is faced (an action acts on what is faced).
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.action_models.rules import Condition, Rule, implied_conditions
from kb_agent.agent.sources import Impasse, ProbeOutcome
from kb_agent.kb import And, Formula


@dataclass(frozen=True)
class DoubtProbe:
    """Take ``action`` where ``doubted`` fails and the rest of the rule holds."""

    action: str
    doubted: Condition
    context: Formula
    key: tuple  # what was doubted: (action, effect, condition), tried once

    def __str__(self) -> str:
        return f"{self.action} where {self.doubted} does not hold (is it needed?)"

    def refused_step(self) -> None:
        return None  # a refusal here says the doubted condition is needed, not an amount


def negation(cond: Condition) -> Condition:
    """The condition that holds exactly where ``cond`` does not (counts are whole)."""
    flip = {"true": ("false", cond.value), "false": ("true", cond.value),
            ">=": ("<=", cond.value - 1), "<=": (">=", cond.value + 1)}
    test, value = flip[cond.test]
    return Condition(cond.feature, test, value)


def doubt_probes(rules: list[Rule], actions: set[str], anchored: set[str]) -> list[DoubtProbe]:
    """The doubt experiments for the rules of ``actions``, the rules with least support
    first (the least evidence behind their choice)."""
    probes = []
    for rule in sorted((r for r in rules if r.action in actions), key=lambda r: (r.support, r.action)):
        fixed = set(implied_conditions(rule.effect))
        for cond in rule.conditions:
            if cond in fixed or (cond.test == "true" and getattr(cond.feature, "predicate", "") in anchored):
                continue
            rest = [c.formula() for c in rule.conditions if c != cond]
            context = And((*rest, negation(cond).formula()))
            probes.append(DoubtProbe(rule.action, cond, context, (rule.action, str(rule.effect), str(cond))))
    return probes


def next_doubt(rules: list[Rule], actions: set[str], anchored: set[str], made: set[tuple]) -> DoubtProbe | None:
    """The first doubt experiment not ``made`` yet (it joins ``made``)."""
    for probe in doubt_probes(rules, actions, anchored):
        if probe.key not in made:
            made.add(probe.key)
            return probe
    return None


class DoubtSource:
    """Doubt experiments on the rules of the actions worth experimenting with, each doubt
    once in the agent's life (a condition settled stays settled)."""

    kind, lifelong = "doubt", True

    def __init__(self) -> None:
        self.made: set[tuple] = set()

    def candidates(self, impasse: Impasse) -> list[DoubtProbe]:
        return [probe for probe in doubt_probes(impasse.rules, impasse.worth(), {impasse.names.facing})
                if probe.key not in self.made]

    def observe(self, probe: DoubtProbe, outcome: ProbeOutcome) -> None:
        self.made.add(probe.key)


__all__ = ["DoubtProbe", "DoubtSource", "doubt_probes", "negation", "next_doubt"]
