"""Closing a gap with action models: rules into a KB, and the planner asked if they suffice.

At a failure, and while an executor learns (on the schedule of :class:`ModelCheck`), the
agent learns rules for the env's actions from every transition it saw and asks the planner
for a plan with them, without the failed operator, from the failure's states. If one
exists, the gap is closed: the rules the plans use join the KB as ground operators
``observed_<action>_<n>``, each carried out by its one env action.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

from kb_agent.agent.action_models.log import TransitionLog
from kb_agent.agent.action_models.rules import Rule, learn_rules, operator_base
from kb_agent.agent.store import ExecutorStore
from kb_agent.agent.writeback import narrowed, scope_formula
from kb_agent.kb import And, Formula, KnowledgeBase, Not, Operator, Provenance, State, conjuncts
from kb_agent.planning import Planner


def observed(op: Operator) -> bool:
    """Whether an operator is an action model the agent learned from transitions."""
    return op.provenance.origin == "observed"


def explains(kb: KnowledgeBase, name: str, args: tuple[str, ...], before: State, after: State) -> bool:
    """Whether operator ``name`` with ``args`` applies in ``before`` and leads to ``after``."""
    return kb.applicable(name, args, before) and kb.apply(name, args, before) == after


Spared = Mapping[str, tuple[dict[str, str], ...]]  # operator -> the scopes of its failed groundings


@dataclass(frozen=True)
class Gate:
    """One more precondition for all groundings of a lifted operator, and the scopes of the
    groundings whose failures it explains (they are no longer narrowed away)."""

    formula: Formula
    answered: tuple[dict[str, str], ...] = ()


Gates = Mapping[str, Gate]  # operator -> its gate


class ModelGaps:
    """The planner closes gaps with rules learned from the transition log."""

    def __init__(self, kb: KnowledgeBase, store: ExecutorStore, log: TransitionLog, planner: Planner,
                 presence: tuple[str, ...] = ()):
        self.kb, self.store, self.log, self.planner = kb, store, log, planner
        self.presence = presence  # fluents whose counts rules test for presence only (see learn_rules)

    def close(self, failed: str, states: list[State], provenance: Provenance) -> list[str]:
        """Learn action models from all evidence; if the planner, with them and without the
        failed operator, reaches the goal from every state in ``states``, put the rules its
        plans use into the KB (and refine the observed operators already there) and return
        the names of the observed operators the plans use; otherwise change nothing, return []."""
        rules, trial = self.trial(failed, provenance)
        used: set[str] = set()
        for state in states:
            plan = self.planner.solve(trial, init=state)
            if not plan.solved:
                return []
            used |= {step.operator for step in plan.plan if observed(trial.operators[step.operator])}
        return self.adopt(rules, failed, used, provenance)

    def trial(self, failed: str, provenance: Provenance, spared: Spared | None = None, gates: Gates | None = None,
              **learning) -> tuple[list[Rule], KnowledgeBase]:
        """Rules from all evidence (``learning``: :func:`learn_rules`' options) and a trial copy
        of the KB with them, without the failed operator (``spared`` and ``gates``: see
        :func:`apply_rules`)."""
        learning.setdefault("presence", self.presence)
        rules = learn_rules(self.log, lambda *t: self.explained(*t, failed=failed), **learning)
        trial = self.kb.snapshot()
        apply_rules(trial, rules, failed, None, provenance, spared, gates)
        return rules, trial

    def adopt(self, rules: list[Rule], failed: str, used: set[str], provenance: Provenance,
              spared: Spared | None = None, gates: Gates | None = None) -> list[str]:
        """The rules named in ``used`` join the KB (the failed operator disabled, or narrowed
        or gated: :func:`apply_rules`), each carried out by its env action; their names."""
        apply_rules(self.kb, rules, failed, used, provenance, spared, gates)
        for name in sorted(used):
            self.store.bind_observed(name)
        return sorted(used)

    def explained(self, action: str, before: State, after: State, failed: str = "") -> bool:
        """Whether an enabled operator of the KB (not an observed one, nor the failed one)
        carried out by this one action predicts the transition."""
        return any(explains(self.kb, name, args, before, after)
                   for name, args in self.store.carried_out_by(self.kb, action, before)
                   if name != failed and not observed(self.kb.operators[name]))


def apply_rules(kb: KnowledgeBase, rules: list[Rule], failed: str, keep: set[str] | None,
                provenance: Provenance, spared: Spared | None = None, gates: Gates | None = None) -> None:
    """Refine the observed operators of ``kb`` with ``rules`` (one whose rule is gone is
    disabled), add the other rules as new operators (only those named in ``keep``, unless
    it is None) and disable the failed operator (unless it is an observed one: those are
    refined instead). A lifted operator ``spared`` names (the failed one, or one that failed
    on the way) is narrowed away from the scopes given (``{"?to": "X"}``: the groundings
    whose env action failed) instead, so its groundings that never failed (toward the
    obstacle that blocked the others, say) stay how their targets are reached. One ``gates``
    names takes its gate (what blocked a grounding, for every grounding but those of the
    thing it names: ``(or (= ?to G) (<= (world G) 0))``) as one more precondition instead,
    for all of them. Names are given
    in the same order every time, so a trial KB and the KB agree on them. A version refined,
    narrowed or gated by a later novelty's evidence than its own is kept beside its new one
    (:meth:`~kb_agent.kb.KnowledgeBase.revise_operator`)."""
    fresh = list(rules)
    for name, op in list(kb.operators.items()):
        if not (op.enabled and observed(op)):
            continue
        same = [r for r in fresh if r.action == op.meta.action and r.operator(name, op.provenance).effects == op.effects]
        if not same:
            kb.disable_operator(name, provenance)
            continue
        fresh.remove(same[0])
        new = same[0].operator(name, op.provenance)
        if new != op:
            kb.revise_operator(name, new, provenance)
    taken: set[str] = set()
    for rule in fresh:
        name = kb.fresh_operator_name(operator_base(rule.action), taken)
        taken.add(name)
        if keep is None or name in keep:
            kb.add_operator(rule.operator(name, provenance))
    spared, gates = spared or {}, gates or {}
    for name in sorted({failed, *spared, *gates} - {""}):
        op = kb.operators.get(name)
        if op is None or not op.enabled or observed(op):
            continue
        gate = gates.get(name)
        if gate is None and not spared.get(name):
            if name == failed:
                kb.disable_operator(name, provenance)
            continue
        answered = {scope_formula(scope) for scope in gate.answered} if gate is not None else set()
        kept = [c for c in conjuncts(op.precondition) if not (isinstance(c, Not) and c.body in answered)]
        new = replace(op, precondition=And(tuple(kept)))
        for scope in spared.get(name, ()):
            if scope_formula(scope) not in answered and Not(scope_formula(scope)) not in conjuncts(new.precondition):
                new = narrowed(new, scope)
        if gate is not None and gate.formula not in conjuncts(new.precondition):
            new = replace(new, precondition=And((*conjuncts(new.precondition), gate.formula)))
        if new != op:
            kb.revise_operator(name, new, provenance)


class ModelCheck:
    """When a learner's progress calls for planning with action models: when the evidence
    shows a new kind of outcome (after ``first`` steps, then twice as long after each check
    that finds no plan, up to ``every``), or every ``every`` steps. ``closed`` names the
    observed operators once a check closed the gap."""

    def __init__(self, gaps: ModelGaps, failed: str, states: list[State], provenance: Provenance,
                 first: int, every: int):
        self.gaps, self.failed, self.states, self.provenance = gaps, failed, states, provenance
        self.every, self.gap = every, first
        self.steps, self.classes = 0, gaps.log.classes()
        self.closed: list[str] = []

    def __call__(self, steps: int) -> bool:
        """True when this check closed the gap (learning should stop)."""
        classes, since = self.gaps.log.classes(), steps - self.steps
        if not ((classes > self.classes and since >= self.gap) or since >= self.every):
            return False
        self.steps, self.classes, self.gap = steps, classes, min(2 * self.gap, self.every)
        self.closed = self.gaps.close(self.failed, self.states, self.provenance)
        return bool(self.closed)
