"""Luck: how often each env action did what its step said in this novelty, and when a run of
misses is too long to be luck.

An action seen both to work and to miss from one KB state (the transition log's ``chance``)
may be unlucky, or blocked by what the KB's facts cannot say: a target the map closes off
misses every time from a state in which, on another map, it worked. The agent
counts, per novelty and env action, the single-action steps that did what their operator
said and those that did not. A run of misses is luck while the action's own rate before the
run makes it likelier than the agent's ``luck_significance``: at an even rate 7 misses in a row are a gap, at
one in five (a target that stays put a step in five) 21, at nine in ten 2. Learning off, a
chance step is tried again as long as the episode's plans last (FF-Replan).

:class:`Chance` holds the agent's decisions on a failed step that may be luck: try it again,
block the state, or repeat a surprise before believing it.
"""

from __future__ import annotations

from collections import Counter

from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.session import Session
from kb_agent.agent.templates import groundings
from kb_agent.agent.monitor import Failure, FailureKind, check
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.store import ExecutorStore
from kb_agent.kb import KnowledgeBase



class Luck:
    """Per env action, this novelty's steps that did what they said (hits) and all of them."""

    def __init__(self) -> None:
        self.hits: Counter[str] = Counter()
        self.tries: Counter[str] = Counter()
        self.label: str | None = None

    def start(self, label: str) -> None:
        """In a new novelty the counts begin again: what an action did before says nothing
        of its luck now."""
        if label != self.label:
            self.hits.clear()
            self.tries.clear()
            self.label = label

    def count(self, action: str, hit: bool) -> None:
        self.tries[action] += 1
        self.hits[action] += hit

    def rate(self, action: str, misses: int = 0) -> float:
        """The action's rate of hits before its last ``misses`` tries (Laplace's rule)."""
        return (self.hits[action] + 1) / (max(self.tries[action] - misses, self.hits[action]) + 2)

    def ran_out(self, action: str, misses: int) -> bool:
        """Whether ``misses`` misses in a row (the last ones counted) are too many for luck."""
        return (1.0 - self.rate(action, misses)) ** misses < DEFAULTS.luck_significance

    def blocked(self, action: str, misses: int) -> None:
        """The last ``misses`` misses were a block, not luck: they leave the count. Else every
        state found blocked lowers the rate, and the next one takes longer to find (see
        docs/decisions/evidence.md)."""
        self.tries[action] -= min(misses, self.tries[action] - self.hits[action])


class Misses:
    """Runs of misses of chance steps, per step (with the state it was taken from), in one
    episode or one impasse: a run too long for the action's luck is a block, and its misses
    leave the luck count."""

    def __init__(self, luck: Luck) -> None:
        self.luck = luck
        self.runs: Counter[tuple] = Counter()

    def add(self, key: tuple) -> int:
        """One more miss of the step ``key``; the run's length."""
        self.runs[key] += 1
        return self.runs[key]

    def ran_out(self, key: tuple, action: str) -> bool:
        return self.luck.ran_out(action, self.runs[key])

    def block(self, key: tuple, action: str) -> None:
        """The step's run was a block, not luck."""
        self.luck.blocked(action, self.runs.pop(key))



class Chance:
    """What the agent does with a blocking failure that may be luck (see the module
    docstring): the env action's luck and the transition log's two outcomes decide."""

    def __init__(self, kb: KnowledgeBase, store: ExecutorStore, log: TransitionLog, luck: Luck,
                 reporter: QuietReporter, retries: bool):
        self.kb, self.store, self.log, self.luck, self.reporter = kb, store, log, luck, reporter
        self.retries = retries  # whether a surprise is repeated before it is believed (experiments and models on)

    def action(self, failure: Failure) -> str | None:
        """The env action of a blocking failure, when the step is that one action and it was
        seen both to work and not from one state in this novelty (it may be luck); else None."""
        executor = self.store.get(failure.operator)
        actions = executor.actions(failure.args) if executor is not None else []
        return actions[0] if len(actions) == 1 and actions[0] in self.log.chance else None

    def unlucky(self, failure: Failure, misses: Misses, learn: bool) -> bool:
        """True when the failed step's action works by chance and its run of misses from this
        state is still luck: not a gap, the agent tries again (FF-Replan replans, so does it).
        Learning off, it always is. A run too long for the action's rate is a block: the
        world seemed to decide by chance where the KB's state hides why (a target the map
        closes off), and the log is told so."""
        if (action := self.action(failure)) is None:
            return False
        step = (failure.operator, failure.args, failure.before)
        run = misses.add(step)
        if not learn or not misses.ran_out(step, action):
            self.reporter.emit("event", f"{failure.operator} missed, as its action may: trying again")
            return True
        self.reporter.emit("event", f"{failure.operator} missed {run} times from one state: blocked here, not unlucky")
        self.log.block(action, failure.before)
        misses.block(step, action)
        return False

    def retried(self, session: Session, failure: Failure) -> bool:
        """A scripted step that did nothing, or not what it said, where its action once did
        otherwise from the same state is tried again, up to ``luck_retries`` times, before anything
        is learned: a surprise is repeated before it is believed. True when the world did it
        after all (the transition log then holds two outcomes from one state in this
        novelty: chance). A target that moved off as it was approached is approached again
        from where the agent stands."""
        executor = self.store.get(failure.operator)
        if not self.retries or executor is None or self.store.learned(failure.operator) is not None:
            return False
        actions = executor.actions(failure.args)
        if len(actions) != 1 or not self.log.conflicts.get(actions[0]):
            return False
        # the same env action, its other arguments read from where the agent is (what it faces now)
        op, template = self.kb.operators[failure.operator], executor.template[0]
        candidates = [failure.args, *groundings(op, template, actions[0], sorted(self.kb.entities))]
        for _ in range(DEFAULTS.luck_retries):
            before = session.state
            if session.done or (failure.kind is FailureKind.PRECONDITION and before != failure.before):
                return False
            args = next((a for a in candidates if executor.can_start(a, before)), None)
            if args is None:
                return False
            taken = len(session.transitions)
            outcome = executor.run(session, args)
            effect = any(t.effect for t in session.transitions[taken:]) and outcome.missed is None
            # what the step said came (more may have): an effect the KB cannot see is no success
            # (an action giving an item the KB has no name for, instead of the one it expects)
            again = check(self.kb, failure.operator, args, before, session.state, effect) if effect else failure
            if again is None or not again.blocking:
                return True
        return False
