"""Which experiment teaches most at an impasse (see :mod:`kb_agent.agent.inquiry` for the loop).

The choice is an env action in a context (what the agent faces, holds and carries) reachable
in at most two predicted steps, whose outcome there the model cannot vouch for. The model
vouches where an operator (of the KB or learned) applies, and where none applies in a context
of things the action was already tried with; it cannot where the action has no model at all
(a new action, or the failed operator's, whose model is gone), nor where none applies but the
context holds a combination of new things the action was never tried with (the KB's
preconditions were written before the novelty: an action A facing a new entity X). Candidates are
ranked by what they may tell about the impasse: first the failed operator's own action (its
missing precondition may be the new thing), then new actions, then known actions facing or
holding something new; within a rank, the fewest steps, then the most new things, then the
most uncertain outcome (the entropy of the action's effect rate since the novelty).

New things: the entities and states the current novelty brought (all since the domain file
if none), a new state or entity gone from where it was seen (a new state S cleared, a new
entity X removed), the new items carried (with how many), and what is faced when it is one of those. Where the failed operator's
precondition holds, its action is tried again only carrying more of some item (a numeric
probe), not holding another. Actions the KB has no operator for and had from the start
(turning, stepping) are not experimented with: no plan uses them; nor are chance actions
(their outcomes teach little), but for the failed step's own where something new holds (a
new entity X removed). A new action never tried is tried once anywhere, new things at hand or not.
As a last resort, an action on a thing the KB names (``A X``, X an entity) that the agent never
saw do anything (selecting, where the KB has no operator that selects) is tried in each
context it was not tried in, as a known one is; bare ones (turning, stepping) are not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.detector import Detector
from kb_agent.agent.templates import template_match
from kb_agent.agent.monitor import Failure
from kb_agent.agent.novel import carried, is_new_action, new_facts, new_things, present
from kb_agent.agent.store import ExecutorStore
from kb_agent.kb import Atom, FluentRef, KnowledgeBase, State


@dataclass(frozen=True)
class Experiment:
    """Env actions to reach a context, then the action tried there."""

    setup: tuple[str, ...]
    action: str
    score: tuple  # (rank, failed precondition holds, -steps, new things, uncertainty): larger first


class Curiosity:
    """Chooses experiments (see the module docstring)."""

    def __init__(self, kb: KnowledgeBase, detector: Detector, store: ExecutorStore, log: TransitionLog):
        self.kb, self.detector, self.store, self.log = kb, detector, store, log
        self.label = ""  # the novelty the agent is in (set at each impasse)
        self.stale: set[tuple] = set()  # (action, context) tried only in words the KB has outgrown

    def choose(self, trial: KnowledgeBase, state: State, info: dict, failure: Failure | None,
               last_resort: bool = False) -> Experiment | None:
        """The experiment of largest expected information gain per step (None: nothing untried).
        As a ``last_resort`` (nothing else is left to try at the impasse), a known action is
        tried in any context it was not seen in since the novelty, whatever the KB predicts
        there and whether or not something new is at hand: the novelty may have changed what
        it does where the KB was sure (a source that now also gives a new item), and so is an
        action on a thing the KB names that was never seen to do anything."""
        # chance outcomes teach little, but for the failed step's own action where something new
        # holds: blocked where the KB could not say why, it may work with the new thing gone
        focus = self._focus(failure)
        actions = [a for a in info["action_names"] if a not in self.log.chance or a in focus]
        new = self.new()
        marked = self._marked(new, state)
        tried, rates, met, most = self._tried(actions, new, marked)
        ranks = self.ranks(trial, actions, failure, last_resort)
        best: Experiment | None = None
        expect = self._predictor(trial)
        for setup, reached in self._reachable(expect, state, actions, new):
            key, facts = self.context(reached, new), self._new_facts(reached, new, marked)
            for action in actions:
                if not ranks[action] or (action, key) in tried:
                    continue  # not worth it, or tried here
                if (self.log.outcome(action, reached) if last_resort else expect(action, reached)) is not None:
                    continue  # an operator (or what was seen) vouches for the outcome
                if last_resort:
                    score = (0, False, -len(setup), 0, _entropy(rates.get(action, 0.5)))
                    if best is None or score > best.score:
                        best = Experiment(setup, action, score)
                    continue
                before = met.get(action, [])
                # the failed operator's precondition holds: what else it needs can only be new
                held = ranks[action] == 3 and self.kb.applicable(failure.operator, failure.args, reached)
                probe = held and _more(key[1], most.get(action, {}))
                if not facts and (new or ranks[action] != 2) and (action, key) not in self.stale and (
                        ranks[action] != 2 or met[action]):
                    continue  # nothing new here (where the novelty brought no new thing but an
                    # action, that action is tried in every context it was not; so is one
                    # tried here only before the KB had the name of what it did; a new action
                    # never tried is tried anywhere once: ``A X`` toward a new entity X, X still there)
                if facts and not probe and any(facts <= other for other in before):
                    continue  # it met these new things together already
                unseen = facts.difference(*before)
                if ranks[action] == 1 and not any(f[0] != "carries" for f in unseen):
                    continue  # a known action is doubted where it faces or holds something new
                score = (ranks[action], held, -len(setup), len(unseen), _entropy(rates.get(action, 0.5)))
                if best is None or score > best.score:
                    best = Experiment(setup, action, score)
        return best

    def ranks(self, trial: KnowledgeBase, actions: list[str], failure: Failure | None,
              last_resort: bool = False) -> dict[str, int]:
        """Per action, 3: the failed operator's action; 2: a new action; 1: a known action
        with a model written before the novelty (as a ``last_resort``, also one on a thing the
        KB names, ``A X``, never seen to do anything); 0: not experimented with (a lifted model
        covers new entities too; an action no operator uses since the start)."""
        focus, new = self._focus(failure), self.new()
        modelled, lifted = self.modelled(trial, actions)

        def rank(action: str) -> int:
            if action in focus:
                return 3
            if action in lifted:
                return 0
            if is_new_action(self.kb, action, new):
                return 2
            if action in modelled:
                return 1
            # it may do something where it was not tried
            untried = not self.log.effective.get(action) and any(w in self.kb.entities for w in action.split()[1:])
            return 1 if last_resort and untried else 0
        return {a: rank(a) for a in actions}

    def context(self, state: State, new: set[str] = frozenset()) -> tuple:
        """What an action's outcome may depend on: the facts, the counts carried (capped), and
        which of the ``new`` entities the world holds (a new entity X removed or not)."""
        names = self.detector.names
        return frozenset(state.atoms), carried(state, names.inventory), present(state, new, names.world)

    def _tried(self, actions: list[str], new: set[str], marked: set) -> tuple[set, dict, dict, dict]:
        """Since the novelty: the (action, context) pairs tried, each action's effect rate, the
        sets of facts about new things each action was tried with, and the most of each item
        it was tried carrying."""
        tried, stale, rates, met, most = set(), set(), {}, {}, {}
        for action in actions:
            effective = [s for s, seen in self.log.effective.get(action, {}).items() if seen.era == self.log.era]
            idle = [s for s, seen in self.log.ineffective.get(action, {}).items() if seen.era == self.log.era]
            contexts = [self.context(s, new) for s in effective + idle]
            # a context described before the KB learned a name it holds (a new state S an
            # entity took on) was not told apart from one without it: not tried yet
            table = {**self.log.effective.get(action, {}), **self.log.ineffective.get(action, {})}
            current = []
            for s, key in zip(effective + idle, contexts):
                outgrown = self.log.unknown_then(table[s].words, table[s].era)
                (stale if outgrown else tried).add((action, key))
                current += [] if outgrown else [s]
            rates[action] = (len(effective) + 1) / (len(effective) + len(idle) + 2)
            met[action] = list({frozenset(self._new_facts(s, new, marked)) for s in current})
            most[action] = {}
            for _, items, _ in contexts:
                for item, n in items:
                    most[action][item] = max(n, most[action].get(item, 0))
        self.stale = stale - tried
        return tried, rates, met, most

    def modelled(self, trial: KnowledgeBase, actions: list[str]) -> tuple[set[str], set[str]]:
        """The env actions some enabled operator of ``trial`` is carried out by, and those of
        them an operator covers by a parameter (``approach {to}``: its model ranges over
        every entity, new ones too)."""
        modelled, lifted = set(), set()
        for name, op in trial.operators.items():
            executor = self.store.get(name)
            if not op.enabled:
                continue
            if op.meta.action is not None:
                modelled.add(op.meta.action)
            elif executor is not None and len(executor.template) == 1:
                template = executor.template[0]
                fits = {a for a in actions if template_match(template, a) is not None}
                modelled |= fits
                lifted |= fits if "{" in template else set()
        return modelled, lifted

    def _predictor(self, trial: KnowledgeBase) -> Callable[[str, State], State | None]:
        """:meth:`predict` in ``trial``, each (action, state) asked once: one choice asks it of
        every state it reaches twice, once to reach further and once to score it."""
        memo: dict[tuple[str, State], State | None] = {}

        def expect(action: str, state: State) -> State | None:
            if (action, state) not in memo:
                memo[action, state] = self.predict(trial, action, state)
            return memo[action, state]
        return expect

    def _reachable(self, expect: Callable[[str, State], State | None], state: State, actions: list[str],
                   new: set[str]):
        """(setup actions, predicted state) for the states at most two predicted steps away."""
        frontier, seen = [((), state)], {self.context(state, new)}
        yield (), state
        for _ in range(2):
            following = []
            for setup, at in frontier:
                for action in actions:
                    after = expect(action, at)
                    if after is None or after == at or self.context(after, new) in seen:
                        continue
                    seen.add(self.context(after, new))
                    following.append(((*setup, action), after))
                    yield (*setup, action), after
            frontier = following

    def predict(self, trial: KnowledgeBase, action: str, state: State) -> State | None:
        """The state the model expects ``action`` to lead to from ``state`` (None: no prediction):
        what the action did from this very state in this novelty, if it was seen (the world is
        deterministic until shown not to be, and evidence beats a model: a KB operator the
        novelty changed still says an item is crafted at a station in a new state S, and a setup built
        on it would be tried without end), else an enabled operator of ``trial`` carried out
        by that one action and applicable there."""
        seen = self.log.outcome(action, state)
        if seen is not None:
            return seen
        return next((trial.apply(name, args, state) for name, args in self.store.carried_out_by(trial, action, state)
                     if trial.applicable(name, args, state)), None)

    def _focus(self, failure: Failure | None) -> set[str]:
        executor = self.store.get(failure.operator) if failure is not None else None
        return set(executor.actions(failure.args)) if executor is not None else set()

    def new(self) -> set[str]:
        """The new things experiments look for: the entities and entity states of the novelty
        the agent is in, or, when it brought none, all those learned since the domain file."""
        return new_things(self.kb, self.label)

    def _marked(self, new: set[str], state: State) -> set[Atom | FluentRef]:
        """The atoms of new states seen since the novelty (a station in a new state S), and the world
        counts of new entities seen in the world since: where one no longer holds, that is a
        new context too (S cleared, a new entity X removed)."""
        states = [state] + [s for table in (*self.log.effective.values(), *self.log.ineffective.values())
                            for s, seen in table.items() if seen.era == self.log.era]
        world = self.detector.names.world
        return ({atom for s in states for atom in s.atoms if atom.predicate in new}
                | {ref for s in states for ref, v in s.values.items()
                   if ref.fluent == world and v > 0 and ref.args and ref.args[0] in new})

    def _new_facts(self, state: State, new: set[str], marked: set) -> frozenset[tuple]:
        names = self.detector.names
        return new_facts(state, new, marked, names.facing, names.inventory)


def _more(carried: tuple, most: dict[str, int]) -> bool:
    """Whether a context carries more of some item than any the action was tried with: where
    the failed operator's precondition holds, only more of what it may consume is worth
    another try (a numeric requirement), not another item held."""
    return any(n > most.get(item, 0) for item, n in carried)


def _entropy(p: float) -> float:
    """Bits of uncertainty in an outcome of probability p."""
    return 0.0 if p in (0.0, 1.0) else -(p * math.log2(p) + (1 - p) * math.log2(1 - p))


__all__ = ["Curiosity", "Experiment"]
