"""Executors: how an operator is carried out in the world, as the paper's triple (I, pi, beta).

Every operator has one. Known operators get a :class:`ScriptedExecutor` from the domain
folder's operator -> action mapping; operators written back after learning get a
:class:`LearnedExecutor` whose policy is a trained network. Both run through a
:class:`~kb_agent.agent.session.Session`, which holds the env, its last observation and
info, and what was seen; a scripted action that did nothing where its outcome hangs on what
the KB's facts cannot say is repaired there (:meth:`~kb_agent.agent.session.Session.seek`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Protocol

from kb_agent.agent.encoding import Goal, Layout
from kb_agent.agent.session import Session
from kb_agent.agent.templates import template_params
from kb_agent.agent.ways import APPROACH
from kb_agent.kb import FluentRef, KnowledgeBase, State

if TYPE_CHECKING:
    from kb_agent.learning import Learner


@dataclass(frozen=True)
class Reserve:
    """What a learned executor leaves for the rest of the plan: the least amount of each
    fluent that the KB's plan from its step on needs (``Practice.reserve``). An env action
    the KB says takes one of them below that amount, from at or above it, is held back while
    the policy acts (in its MDP too). The operator's effects are the policy's goal, and a
    policy rewarded for them alone spends on the way what the plan needs next (an item a
    later step needs crafted into another, and no plan left; see docs/decisions/evidence.md)."""

    keep: tuple[tuple[FluentRef, float], ...] = ()

    def __bool__(self) -> bool:
        return bool(self.keep)

    def text(self) -> str | None:
        """The operator meta's form: ``inventory X 2, world Y 1``."""
        return ", ".join(" ".join([ref.fluent, *ref.args, f"{amount:g}"]) for ref, amount in self.keep) or None

    @classmethod
    def parse(cls, text: str | None) -> Reserve:
        keep = []
        for part in (text or "").split(", "):
            if part.strip():
                symbol, *args, amount = part.split()
                keep.append((FluentRef(symbol, tuple(args)), float(amount)))
        return cls(tuple(keep))

    def broken(self, before: State, after: State) -> bool:
        """Whether going from ``before`` to ``after`` takes a kept fluent below its amount."""
        return any((after.values.get(ref) or 0) < amount <= (before.values.get(ref) or 0) for ref, amount in self.keep)


@dataclass
class Outcome:
    """How an executor's run ended."""

    completed: bool  # beta reached (scripted: every action taken; learned: goal reached)
    steps: int
    message: str = ""
    # a lone scripted action that did nothing and was not repaired: the state and reason where
    # it missed (a repair that walked on leaves the agent elsewhere; the miss is judged there)
    missed: tuple[State, str] | None = None

    def judged(self, state: State) -> State:
        """The state the step is judged in: where a lone action missed, else ``state``."""
        return state if self.missed is None else self.missed[0]


class Executor(Protocol):
    """How one operator is carried out: the paper's initiation set, policy and termination."""

    operator: str
    template: tuple[str, ...]  # env action templates it runs in order (empty: a learned policy)

    def actions(self, args: tuple[str, ...]) -> list[str]: ...  # the env actions, when known ahead

    def can_start(self, args: tuple[str, ...], state: State) -> bool: ...  # I

    def run(self, session: Session, args: tuple[str, ...]) -> Outcome: ...  # pi until beta


@dataclass
class ScriptedExecutor:
    """Env actions from a template such as ``["approach {to}"]`` for ``approach ?from ?to``."""

    kb: KnowledgeBase
    operator: str
    template: tuple[str, ...]

    def actions(self, args: tuple[str, ...]) -> list[str]:
        op = self.kb.operators[self.operator]
        names = {name.lstrip("?"): value for name, value in op.binding(args).items()}
        return [action.format(**names) for action in self.template]

    def can_start(self, args: tuple[str, ...], state: State) -> bool:
        return self.kb.applicable(self.operator, args, state)

    def run(self, session: Session, args: tuple[str, ...]) -> Outcome:
        """The template's actions in turn; a lone action that did nothing where it may hang on
        where the agent stands is tried elsewhere (:meth:`Session.seek`), and an approach of
        a type the world's ``approach`` does not serve turns to face one beside the agent
        (:func:`~kb_agent.agent.places.face`); both only where the session keeps places (the
        methods with action models: the paper's baselines act as the paper's agent does)."""
        first = session.steps
        for i, action in enumerate(self.actions(args)):
            if not session.step(action) and not (action.startswith(APPROACH) and session.face(action[len(APPROACH):])):
                return Outcome(False, session.steps - first, f"the world has no action {action!r}")
            if session.done:
                return Outcome(i == len(self.template) - 1, session.steps - first, "the episode ended")
            if len(self.template) == 1 and not session.info["action_effect"]:
                missed = (session.state, session.info.get("reason", ""))
                if not session.seek(action):
                    return Outcome(True, session.steps - first, missed=missed)
        return Outcome(True, session.steps - first)


@dataclass
class LearnedExecutor:
    """A trained goal-conditioned (or plain) policy run until its operator's effects hold."""

    kb: KnowledgeBase
    operator: str
    learner: Learner
    goal_operator: str  # whose effects are the goal: the initial-domain operator it stands in for
    max_steps: int = 60
    template: tuple[str, ...] = ()
    first: tuple[str, ...] = ()  # env action templates tried before the policy (see _known_first)
    hold: Callable[[State], set[str]] | None = None  # env actions held back in a state (see Reserve)

    def actions(self, args: tuple[str, ...]) -> list[str]:
        return []  # a policy's actions depend on what it sees

    def can_start(self, args: tuple[str, ...], state: State) -> bool:
        return self.kb.applicable(self.operator, args, state)

    def goal(self, layout: Layout, args: tuple[str, ...], state: State) -> Goal:
        return layout.goal(state, self.kb.apply(self.goal_operator, args, state))

    def run(self, session: Session, args: tuple[str, ...],
            keeping: Callable[[State], set[str]] | None = None) -> Outcome:
        """The known actions first, then the policy until the goal holds; ``keeping``: what the
        plan the step is part of holds back, besides the reserve (``ExecutorStore.keeping``)."""
        layout = Layout(self.kb)
        goal = self.goal(layout, args, session.state)
        tried = self._known_first(session, args)
        if goal.reached(layout.feature_values(session.state)):
            return Outcome(True, tried)
        holds = [h for h in (self.hold, keeping) if h is not None]
        hold = (lambda state: set().union(*(h(state) for h in holds))) if holds else None
        steps, reached = run_policy(session, self.learner, layout, goal, self.max_steps, hold)
        return Outcome(reached, tried + steps, "" if reached else "the learned policy did not reach its goal")

    def _known_first(self, session: Session, args: tuple[str, ...]) -> int:
        """The superseded operator's own actions (``first``), where its failure left the world
        as it was: the learned policy is its repair, for where it is refused, not its
        replacement where it still works (for an operator that works on most maps, a policy
        trained mostly where it is refused wanders where it works, spending what the plan
        needs until no plan is left; see docs/decisions/evidence.md). Steps taken."""
        steps = 0
        for action in ScriptedExecutor(self.kb, self.operator, self.first).actions(args) if self.first else ():
            if session.done or not session.step(action):
                break
            steps += 1
        return steps


def run_policy(session: Session, learner: Learner, layout: Layout, goal: Goal, max_steps: int,
               hold: Callable[[State], set[str]] | None = None) -> tuple[int, bool]:
    """Act greedily with a learned policy until the goal holds, the episode ends or
    ``max_steps`` pass, never taking what ``hold`` holds back; returns (steps taken, goal
    reached)."""
    dead_ends, cycles = DeadEnds(), Cycles()
    for step in range(max_steps + 1):
        state = session.state
        values = layout.feature_values(state)
        if goal.reached(values):
            return step, True
        if step == max_steps or session.done:
            return step, False
        obs = {"observation": layout.observation(session.obs, session.info, values),
               "desired_goal": goal.vector(), "achieved_goal": goal.achieved(values)}
        mask = cycles.mask(obs, dead_ends.mask(obs, layout.action_mask(session.info["action_names"])))
        if hold is not None:
            mask = held_back(mask, layout, hold(state))
        action = learner.act(obs, action_mask=mask, greedy=True)
        cycles.took(obs, action)
        session.step(layout.actions[action])
        if not session.info["action_effect"]:
            dead_ends.add(obs, action)
    return max_steps, False


def held_back(mask, layout: Layout, actions: set[str]):
    """``mask`` with the env ``actions`` masked too, unless that leaves nothing."""
    return _without(mask, sorted(layout.action_index[a] for a in actions if a in layout.action_index))


def _without(mask, actions):
    """``mask`` with ``actions`` masked too, unless that leaves nothing."""
    if not actions:
        return mask
    narrowed = mask.copy()
    narrowed[list(actions)] = False
    return narrowed if narrowed.any() else mask


class DeadEnds:
    """Actions that did nothing at an input: a deterministic greedy policy would repeat them
    for ever, so they are masked until the input changes. The input is the whole observation
    (LiDAR included), not the KB's state: where an action works hangs on more than the facts
    (an item placed only with free cells all round), and keyed on the facts a place that
    refused it masked it everywhere else the agent walked with the same facts."""

    def __init__(self) -> None:
        self._tried: dict[bytes, set[int]] = {}

    def add(self, obs: dict, action: int) -> None:
        self._tried.setdefault(obs["observation"].tobytes(), set()).add(action)

    def mask(self, obs: dict, mask):
        return _without(mask, self._tried.get(obs["observation"].tobytes()))


class Cycles:
    """A greedy policy's way out of a cycle: where its input comes back within one run, each
    action it chose there before led back to the same input, and a deterministic policy
    would go round again until its steps run out (approach X, approach Y, carrying one unit
    of an item fewer than Y needs; masked at X, its next choices fetched the last unit; see
    docs/decisions/evidence.md). So the actions it
    took at an input seen before are masked there, unless nothing else is left. The input
    is the whole observation (LiDAR included), not the KB's state: turning twice where the
    facts stay the same is no cycle. Nor is an action that leaves the input as it was but
    did something (a hidden counter: an entity that gives an item every second interaction); one that
    did nothing at all is :class:`DeadEnds`' to mask."""

    def __init__(self) -> None:
        self._taken: dict[bytes, set[int]] = {}
        self._last: tuple[bytes, int] | None = None

    @staticmethod
    def _key(obs: dict) -> bytes:
        return obs["observation"].tobytes() + obs["desired_goal"].tobytes()

    def took(self, obs: dict, action: int) -> None:
        key = self._key(obs)
        self._taken.setdefault(key, set()).add(int(action))
        self._last = key, int(action)

    def mask(self, obs: dict, mask):
        key = self._key(obs)
        if self._last is not None and self._last[0] == key:  # in place: no cycle through other inputs
            self._taken[key].discard(self._last[1])
        self._last = None
        return _without(mask, self._taken.get(key))


def scripted_executors(kb: KnowledgeBase, mapping: dict[str, list[str]]) -> dict[str, ScriptedExecutor]:
    """One scripted executor per operator that the mapping names."""
    return {name: ScriptedExecutor(kb, name, tuple(actions)) for name, actions in mapping.items()
            if name in kb.operators}


def lifted_template(executor) -> str | None:
    """The template of a scripted executor that is one env action naming a parameter
    (``approach {to}``): its groundings are one action family. None for any other."""
    if isinstance(executor, ScriptedExecutor) and len(executor.template) == 1 and template_params(executor.template[0]):
        return executor.template[0]
    return None
