"""Experiment sources: where the one-step experiments of :mod:`~kb_agent.agent.curiosity`
have nothing left at an impasse, hypotheses the KB can state, each tested in a context the
planner reaches.

A *source* proposes experiments of one kind; each experiment is an env action to take where a
formula holds (its *context*). The inquiry gathers every registered source's candidates
(:data:`SOURCES`) and makes the one whose context is nearest: fewest relaxed steps away
(:func:`~kb_agent.kb.reachability.depth`, a lower bound on the plan's length, at any depth),
ties to the earlier source and its own order. It plans the way to that context with the KB's
own operators, takes the action once there, and tells the source what came of it
(:class:`ProbeOutcome`), so a source that searches (the amounts) narrows its search. A
context the relaxation cannot reach is passed over, costing nothing (the models learned
from the next step may reach it). Every step is
evidence for the action models, whatever the source meant to test. A new kind of experiment
is one class with ``candidates`` and ``observe`` and one entry in :data:`SOURCES`.

Sources are made fresh at each impasse (what they tried is forgotten with it), but for those
marked ``lifelong``, whose experiments are worth making once in the agent's life.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from importlib import import_module
from typing import Callable, Protocol

from kb_agent.agent.action_models.rules import Rule
from kb_agent.agent.monitor import Failure, FailureKind
from kb_agent.agent.reachability import unreachable
from kb_agent.agent.spec import DetectorMap
from kb_agent.agent.store import ExecutorStore
from kb_agent.kb import FluentRef, Formula, KnowledgeBase, State, holds


class Probe(Protocol):
    """An experiment: ``action`` taken once where ``context`` holds."""

    action: str
    context: Formula

    def refused_step(self) -> Refusal | None:
        """Where the world refused the action in the context: the step as a refusal the amount
        searches take up (it may need more of what it consumes), or None where that teaches
        them nothing."""


@dataclass(frozen=True)
class ProbeOutcome:
    """What came of an experiment: whether its context was reached, and, where it was,
    whether the action had an effect; where it was not, whether a plan led toward it (the way
    there surprised: the models changed, and the same context may be reached next time) or
    none did (out of reach, as far as the KB knows)."""

    reached: bool
    effect: bool = False
    planned: bool = False
    far: int = 0  # the steps of a plan there longer than the caller had left (then not made)


@dataclass(frozen=True)
class Refusal:
    """A step the world refused where the KB's precondition for it held: the operator, its
    arguments, the env action, and the precondition that held (the operator's own, or a role
    experiment's, with a new entity in a gone one's place)."""

    operator: str
    args: tuple[str, ...]
    action: str
    precondition: Formula


@dataclass
class Impasse:
    """What a source may look at: the KB as written (``kb``), the trial KB with the action
    models (``trial``: plans to a context use it), the failure (None: no plan from the start),
    the state, the env's action names, the new things of the novelty, the learned rules, the
    actions worth experimenting with (``worth``, asked only by the sources that need it), the
    states an action was tried from since the novelty (``tried``), the steps refused where
    the KB's precondition held (``refused``), where the episode began (``start``), and the
    most of a fluent seen before the impasse began (``most``)."""

    kb: KnowledgeBase
    trial: KnowledgeBase
    store: ExecutorStore
    failure: Failure | None
    state: State
    actions: tuple[str, ...]
    new: set[str]
    names: DetectorMap
    rules: list[Rule]
    worth: Callable[[], set[str]] = field(default=lambda: set())
    tried: Callable[[str], list[State]] = field(default=lambda action: [])  # where an action was tried since the novelty
    refused: list[Refusal] = field(default_factory=list)  # the failed step's, then refused role experiments'
    reached: set[str] | None = None  # the facts the relaxation reaches from the state (None: not worked out)
    start: State | None = None  # where the episode began (None: not known)
    most: Callable[[FluentRef], float] = field(default=lambda ref: math.inf)  # the most of a fluent seen before the impasse


class Source(Protocol):
    kind: str
    lifelong: bool

    def candidates(self, impasse: Impasse) -> list[Probe]:
        """The experiments it would make now, none made yet, best first."""

    def observe(self, probe: Probe, outcome: ProbeOutcome) -> None:
        """What came of one of its experiments (it is made: not a candidate again, but where
        the source's search says otherwise)."""


def run_probe(kb: KnowledgeBase, probe: Probe, session, planner, follow, left: int | None = None) -> ProbeOutcome:
    """Plan to the probe's context with the KB's operators, go there (``follow``: the
    inquiry's monitored plan following), and try the action once. A context the relaxed
    reachability already shows out of reach costs no planner call (proving it unsolvable
    can take the engine minutes: every count combination is a state). Where the plan there and
    the action take more env steps than the ``left`` the caller has (each step takes one at
    least), nothing is done, and the outcome says how far it was (``far``)."""
    way = context_kb(kb, probe)
    if not in_context(way, probe, session.state):
        if unreachable(way, session.state, explain=False)[0]:
            return ProbeOutcome(False)
        plan = planner.solve(way, init=session.state)
        if not plan.solved:
            return ProbeOutcome(False)
        if left is not None and len(plan.plan) >= left:
            return ProbeOutcome(False, far=len(plan.plan))
        if not follow(way, plan, session) or not in_context(way, probe, session.state) or session.done:
            return ProbeOutcome(False, planned=True)
    first = len(session.transitions)
    session.step(probe.action)
    return ProbeOutcome(True, any(t.effect for t in session.transitions[first:]))


def context_kb(kb: KnowledgeBase, probe: Probe) -> KnowledgeBase:
    """A copy of ``kb`` whose goal is the probe's context (to plan the way there)."""
    copy = kb.snapshot()
    copy.set_task(replace(copy.task, goal=probe.context))
    return copy


def in_context(kb: KnowledgeBase, probe: Probe, state: State) -> bool:
    return holds(probe.context, state, kb.universe())


def refusal_of(kb: KnowledgeBase, store: ExecutorStore, failure: Failure | None) -> Refusal | None:
    """The failed step as refused where the KB's precondition held (None: no failure, not a
    refusal, or not one env action)."""
    if failure is None or failure.kind is not FailureKind.PRECONDITION or failure.operator not in kb.operators:
        return None
    op = kb.operators[failure.operator]
    action = one_action(kb, store, failure.operator, failure.args)
    return None if action is None else Refusal(failure.operator, failure.args, action,
                                               op.precondition.bind(op.binding(failure.args)))


def one_action(kb: KnowledgeBase, store: ExecutorStore, operator: str, args: tuple[str, ...]) -> str | None:
    """The one env action an operator's grounding is carried out by (None: not one)."""
    executor = store.get(operator) if operator in kb.operators else None
    actions = executor.actions(args) if executor is not None else []
    return actions[0] if len(actions) == 1 else None


# the registered sources, in the order they are asked (``module:class``, imported when first
# asked): a gone entity's part taken by a new one, an item held for the refused step, more of
# what it consumes, then a learned rule's condition doubted
SOURCES: tuple[str, ...] = (
    "kb_agent.agent.roles:RoleSource",
    "kb_agent.agent.selection:SelectionSource",
    "kb_agent.agent.amounts:AmountSource",
    "kb_agent.agent.doubts:DoubtSource",
)


def sources(lifelong: dict[str, Source]) -> list[Source]:
    """The registered sources in order, fresh for an impasse, but the ``lifelong`` ones kept
    (``lifelong`` is the agent's: the first call fills it)."""
    made = []
    for entry in SOURCES:
        module, name = entry.split(":")
        source = getattr(import_module(module), name)()
        if source.lifelong:
            source = lifelong.setdefault(source.kind, source)
        made.append(source)
    return made


__all__ = ["SOURCES", "Impasse", "Probe", "ProbeOutcome", "Refusal", "Source", "context_kb", "in_context", "one_action",
           "refusal_of", "run_probe", "sources"]
