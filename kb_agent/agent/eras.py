"""Eras: the superseded versions of a KB's operators grouped by the novelty they held in,
the hypotheses the agent plans with where its current operators give no plan.

A novelty retires what it contradicts (disabled, or kept beside its new version:
:meth:`~kb_agent.kb.KnowledgeBase.revise_operator`), so the KB holds every world it passed
through. A world that comes back comes back whole: the versions that held together in one
era are tried together, the most recent era first, then all of them at once. Planning with
every version at once is the widest hypothesis but the hardest search (near-duplicate
operators multiply the branching), and one era's problem is refuted by relaxed
reachability in milliseconds where it has no plan.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.action_models.closing import explains
from kb_agent.agent.session import Transition
from kb_agent.agent.templates import entities_in
from kb_agent.agent.monitor import Failure
from kb_agent.agent.reporter import QuietReporter
from kb_agent.kb import KnowledgeBase, Operator, Provenance, State, operator_era
from kb_agent.planning import Planner, PlanResult

if TYPE_CHECKING:
    from kb_agent.agent.store import ExecutorStore


def held_elsewhere(op: Operator) -> bool:
    """Whether a disabled operator is a version that held in an era before the novelty that
    retired it (not a model refuted in the novelty it was made in)."""
    return not op.enabled and op.meta.retired not in (None, operator_era(op))


def chronology(kb: KnowledgeBase) -> list[str]:
    """The novelties of the KB's operators in the order they were met: operators are kept in
    the order they were added (a file keeps that order), each with the novelty it was made
    in; a novelty that only revised operators comes after those."""
    made = [op.provenance.novelty or op.provenance.origin for op in kb.operators.values()]
    return list(dict.fromkeys([*made, *(op.meta.revised for op in kb.operators.values() if op.meta.revised)]))


def hypotheses(kb: KnowledgeBase, usable: Callable[[str], bool]) -> list[tuple[str, list[str]]]:
    """The sets of superseded versions to plan with, in the order tried, each with its era:
    one era's (most recent first), then all of them (``"all"``) where there are several. A
    version whose model an enabled operator or an earlier one of its set already has is
    left out (it adds branching, not knowledge); ``usable``: whether a version may be tried
    (it has an executor and did not surprise in this episode)."""
    current = {_model(op) for op in kb.enabled_operators()}
    by_era: dict[str, list[str]] = {}
    models: dict[str, set] = {}
    for name, op in kb.operators.items():
        if held_elsewhere(op) and usable(name) and _model(op) not in current:
            era = operator_era(op)
            if _model(op) not in models.setdefault(era, set()):
                models[era].add(_model(op))
                by_era.setdefault(era, []).append(name)
    tries = [(era, by_era[era]) for era in reversed(chronology(kb)) if era in by_era]
    if len(tries) > 1:
        seen: set = set()
        every = [name for _, names in tries for name in names
                 if not (_model(kb.operators[name]) in seen or seen.add(_model(kb.operators[name])))]
        tries.append(("all", every))
    return tries


class Refutations:
    """How often each version held in an earlier world was contradicted in one episode: a
    step whose env action carries the version out where its precondition holds, and after
    which a fact it changes has another value than it says. Read from the episode's
    transitions as they come (:meth:`read`); a version contradicted more often than chance
    allows is not a hypothesis of that episode (the world it held in is not this one). A step
    of an action seen to work by chance (``chance``) contradicts nothing."""

    def __init__(self, kb: KnowledgeBase, store: ExecutorStore, chance: set[str] = frozenset()) -> None:
        self.kb, self.store, self.chance = kb, store, chance
        self.count: Counter[str] = Counter()
        self._read = 0

    def read(self, transitions: list[Transition]) -> None:
        """Count the contradictions in the transitions not read yet."""
        versions = [name for name, op in self.kb.operators.items() if held_elsewhere(op)]
        universe = self.kb.universe()
        for step in transitions[self._read:]:
            if step.action in self.chance:
                continue
            context = entities_in(step.before)
            for name in versions:
                op = self.kb.operators[name]
                if any(op.applicable(args, step.before, universe)
                       and _contradicts(op.apply(args, step.before, universe), step.before, step.after)
                       for args in self.store.carries_out(self.kb, name, step.action, context)):
                    self.count[name] += 1
        self._read = len(transitions)

    def beyond(self, allowed: int) -> set[str]:
        """The versions contradicted more than ``allowed`` times."""
        return {name for name, n in self.count.items() if n > allowed}


def _contradicts(predicted: State, before: State, after: State) -> bool:
    """Whether a fact the prediction changes from ``before`` has another value ``after``."""
    changed = predicted.atoms ^ before.atoms
    if any((atom in predicted.atoms) != (atom in after.atoms) for atom in changed):
        return True
    return any(after.values.get(ref) != value for ref, value in predicted.values.items()
               if before.values.get(ref) != value)


def _model(op: Operator) -> tuple:
    return op.params, op.precondition, op.effects


class Trials:
    """Trial KBs with superseded versions enabled (or current ones set aside), one per
    hypothesis tried. The same version enabled again is the same operator object, so an
    unchanged KB with the same hypothesis is the same domain text to the planner (its kept
    text and cache apply), where a copy made afresh for every episode would be written out again."""

    def __init__(self) -> None:
        self._made: dict[tuple[int, bool], tuple[Operator, Operator]] = {}  # (id(op), enabled) -> (op, its copy)
        self.worked: str | None = None  # the era of the hypothesis that last gave a plan

    def with_enabled(self, kb: KnowledgeBase, names: list[str], disabled: set[str] = frozenset()) -> KnowledgeBase:
        """A snapshot of ``kb`` with the versions ``names`` enabled and those ``disabled`` not."""
        if len(self._made) > 4096:
            self._made.clear()
        trial = kb.snapshot()
        for name, enabled in [*((n, False) for n in sorted(disabled)), *((n, True) for n in names)]:
            op = trial.operators[name]
            if op.enabled == enabled:
                continue
            kept = self._made.get((id(op), enabled))
            if kept is None or kept[0] is not op:
                kept = self._made[id(op), enabled] = (op, replace(op, enabled=enabled))
            trial.operators[name] = kept[1]
        return trial


class Eras:
    """The worlds a KB passed through, put to use: a superseded version brought back where a
    step does what it predicts (:meth:`recall`), and superseded versions planned with, one
    era's at a time, where the current operators give no plan (:meth:`plan`)."""

    def __init__(self, kb: KnowledgeBase, store: ExecutorStore, models: TransitionLog, planner: Planner,
                 reporter: QuietReporter) -> None:
        self.kb, self.store, self.models, self.planner, self.reporter = kb, store, models, planner, reporter
        self.trials = Trials()  # superseded versions enabled, as hypotheses

    def enter(self) -> None:
        """A new world: no era is known to hold in it."""
        self.trials.worked = None

    def recall(self, label: str, failure: Failure, transitions: list[Transition],
               dropped: set[str] = frozenset()) -> str | None:
        """Where the step that failed (the operator's one env step, the last of ``transitions``)
        is what a version held in an earlier world predicts (the most recent era first; not one
        ``dropped`` in this episode), that version is brought back in the failed operator's
        place: the failed one, and the version that had superseded the one brought back, are
        kept disabled as the versions of their own worlds. One transition, nothing learned
        anew. Not over an operator itself brought back in this novelty, ``label`` (an outcome
        that varies by chance would swap two versions for ever). The version brought back, or
        None."""
        step = transitions[-1] if transitions else None
        if step is None or (step.before, step.after) != (failure.before, failure.observed):
            return None
        provenance = Provenance("observed", label)
        if any(c.action == "reinstated" and c.name == failure.operator and c.provenance == provenance
               for c in self.kb.history):
            return None
        recent = {era: k for k, era in enumerate(chronology(self.kb))}
        for name in sorted(self.superseded(dropped), key=lambda n: -recent.get(operator_era(self.kb.operators[n]), -1)):
            trial = self.trials.with_enabled(self.kb, [name])
            if any(found == name and explains(trial, name, args, step.before, step.after)
                   for found, args in self.store.carried_out_by(trial, step.action, step.before)):
                self.kb.reinstate_operator(name, provenance)
                for other in (failure.operator, self.kb.operators[name].meta.successor):
                    if other is not None and other != name and self.kb.operators[other].enabled:
                        self.kb.disable_operator(other, provenance)
                self.models.follow(self.kb)
                self.reporter.emit("event", f"{failure.operator} did here what {name}, held in "
                                   f"{operator_era(self.kb.operators[name])}, says: {name} is back in its place")
                return name
        return None

    def superseded(self, dropped: set[str] = frozenset()) -> list[str]:
        """The superseded versions that may hold again (:func:`held_elsewhere`),
        with an executor, not ``dropped``."""
        return [name for name, op in self.kb.operators.items()
                if held_elsewhere(op) and name not in dropped and self.store.get(name) is not None]

    def plan(self, state: State, dropped: set[str], kb: KnowledgeBase | None = None) -> PlanResult | None:
        """Where the current operators of ``kb`` (None: the agent's; else the agent's with some
        set aside) give no plan (a world the agent passed through may have come back): a plan
        with superseded versions enabled too, as hypotheses, one era's at a time
        (:func:`hypotheses`; the single era that last gave a plan in this
        novelty first); None when none gives one. One that surprises
        is dropped for the episode; planning stays as it was where a plan exists."""
        usable = lambda name: name not in dropped and self.store.get(name) is not None  # noqa: E731
        kb = self.kb if kb is None else kb
        # the era that last gave a plan first: a world that came back stays back a while, and
        # a hypothesis that has no plan can cost the planner its whole timeout to say so
        for era, names in sorted(hypotheses(kb, usable), key=lambda hypothesis: hypothesis[0] != self.trials.worked):
            plan = self.planner.solve(self.trials.with_enabled(kb, names), init=state)
            if plan.solved:
                # "all" gives a plan wherever one era does: first always, it would join the
                # eras for good and run the hardest search first
                self.trials.worked = era if era != "all" else self.trials.worked
                self.reporter.emit("event", f"no plan with the current operators; with those of {era}: "
                                   + ", ".join(sorted({s.operator for s in plan.plan} & set(names))))
                return plan
        return None
