"""Action models learned from every transition the agent sees (beyond the paper).

The paper closes a novelty's gap with RL alone. Here every env step the agent takes, while
executing plans and while exploring for an executor, is also evidence of what its action
does, in the KB's terms. From that evidence each env action gets *rules*:

- transitions are grouped by their **effect**: the atoms added and deleted and the numeric
  changes (e.g. ``collect_water``: ``(inventory water)`` +1);
- for each effect a **sequential-covering** learner (as in CN2 / FOIL) finds conjunctions of
  conditions, atoms true or false and thresholds ``(>= f v)`` / ``(<= f v)``, that hold in
  the states the action had that effect from and in none of those it had another (or no)
  effect from. Conditions are chosen greedily by FOIL's gain, atoms before counts; a rule
  stops growing as soon as it excludes every counter-example, so it is the most general
  one the evidence allows, and execution monitoring adds the counter-examples that refine
  it. A count an effect decreases is always required to be at least the decrease;
- an action whose outcome is not a function of the KB state (``forward`` lands on whatever
  the map holds) shows conflicting outcomes from one state and gets no rule;
- a novelty can change what an action does, so each transition carries its *era* (the
  novelty the agent was in), and the era is one more feature a rule may test. A rule that
  holds only in a past era (``break`` fells a tree bare-handed, before the axe novelty) is
  dropped; a test that the current era passes is left out of the operator;
- a state is described in the words the KB had when it was seen. A fact about a predicate
  or entity the KB learned of later *in the same era* (``on_fire``, seen burning before the
  fire's diagnosis named it) is *unknown* there, not false, and no condition holds on an
  unknown value; in an earlier era, the novelty had not happened, so such facts are false.

Each rule becomes a ground operator ``observed_<action>_<n>`` carried out by that one action,
so the planner can chain what exploration found (e.g. pick up the bowl, collect water five
times, put out the fire, craft) where RL would need a far longer horizon. Positives that an
enabled operator of the KB already predicts are left out: only new knowledge makes rules.

>>> log = TransitionLog()
>>> log.add("collect_water", before, after)   # doctest: +SKIP
>>> rules = learn_rules(log)                    # doctest: +SKIP
"""

from __future__ import annotations

import gzip
import json
import math
import re
from collections import Counter, OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

import numpy as np

from kb_agent.errors import KBAgentError
from kb_agent.kb import Add, And, Atom, Compare, Delete, FluentRef, Not, Num, NumericEffect, Operator, State
from kb_agent.kb.formulas import TRUE

# (atoms added, atoms deleted, numeric changes); None: the KB state did not change
Effect = tuple[frozenset[Atom], frozenset[Atom], tuple[tuple[FluentRef, float], ...]]


def effect_of(before: State, after: State) -> Effect | None:
    deltas = tuple(sorted(((ref, after.values[ref] - before.values.get(ref, 0)) for ref in after.values
                           if after.values[ref] != before.values.get(ref, 0)), key=lambda x: str(x[0])))
    adds, deletes = after.atoms - before.atoms, before.atoms - after.atoms
    if not (adds or deletes or deltas):
        return None
    return frozenset(adds), frozenset(deletes), deltas


@dataclass
class Seen:
    """What the log knows of one start state of an action: the newest outcome from it, how
    often that outcome was seen, and the era and vocabulary it was last seen in."""

    effect: Effect | None
    times: int
    era: int
    words: int  # index into TransitionLog.words


class TransitionLog:
    """Every transition seen, per env action, deduplicated by the state it started from.

    The newest outcome from a state wins (a novelty can change what an action does); a state
    seen again with another outcome counts as a conflict of that action. Each action keeps
    at most ``cap`` states with an effect and ``cap`` without, the newest."""

    def __init__(self, cap: int = 3000):
        self.cap = cap
        self.effective: dict[str, OrderedDict[State, Seen]] = {}  # states the action changed
        self.ineffective: dict[str, OrderedDict[State, Seen]] = {}  # states it did nothing in
        self.conflicts: Counter[str] = Counter()
        self.seen: Counter[str] = Counter()
        self.support: Counter[tuple[str, Effect]] = Counter()  # how often each effect was seen
        self.era, self.era_label = 0, ""
        self.words: list[frozenset[str] | None] = [None]  # vocabularies (None: everything)
        self.words_era: list[int] = [0]  # the era each vocabulary began in

    def set_words(self, names) -> None:
        """The names of the KB's predicates and entities, for the states seen from now on."""
        names = frozenset(names)
        if names != self.words[-1]:
            self.words.append(names)
            self.words_era.append(self.era)

    def unknown_then(self, index: int, era: int) -> frozenset[str]:
        """Names learned after vocabulary ``index`` within ``era``: facts about them in a
        state seen in that vocabulary are unknown."""
        later = [w for w, e in zip(self.words[index + 1:], self.words_era[index + 1:]) if e == era and w]
        return frozenset().union(*later) - (self.words[index] or frozenset()) if later else frozenset()

    def start_era(self, label: str) -> None:
        """The agent is in a new novelty (``label``): what it sees now may contradict the past."""
        if label != self.era_label:
            self.era += 1 if self.era_label else 0
            self.era_label = label

    def add(self, action: str, before: State, after: State) -> None:
        effect = effect_of(before, after)
        self.seen[action] += 1
        effective = self.effective.setdefault(action, OrderedDict())
        ineffective = self.ineffective.setdefault(action, OrderedDict())
        old = effective.get(before) or ineffective.get(before)
        if effect is not None:
            self.support[action, effect] += 1
        if old is not None and old.effect == effect:
            old.times += 1
            old.era, old.words = self.era, len(self.words) - 1
            return
        if old is not None:
            self.conflicts[action] += 1
            effective.pop(before, None)
            ineffective.pop(before, None)
        table = effective if effect is not None else ineffective
        table[before] = Seen(effect, 1, self.era, len(self.words) - 1)
        if len(table) > self.cap:
            table.popitem(last=False)

    def classes(self, min_support: int = 3) -> int:
        """How many (action, effect) pairs have been seen from ``min_support`` states: when it
        grows, there is something new to plan with."""
        return sum(1 for n in self.support.values() if n >= min_support)

    def actions(self) -> list[str]:
        return sorted(self.effective)

    def __len__(self) -> int:
        return sum(map(len, self.effective.values())) + sum(map(len, self.ineffective.values()))

    def deterministic(self, action: str, tolerance: float = 0.05) -> bool:
        """Whether the action's outcome looks like a function of the KB state: few of the
        states it was taken from showed two outcomes."""
        states = len(self.effective.get(action, ())) + len(self.ineffective.get(action, ()))
        return self.conflicts[action] <= max(3, tolerance * states)

    # --- on disk: beside a written domain, so a resumed run learns from all it saw ---------

    def save(self, path: Path) -> None:
        def row(state: State, seen: Seen) -> list:
            return [_state_data(state), seen.times, [seen.era, seen.words]]
        data = {"cap": self.cap, "conflicts": dict(self.conflicts), "seen": dict(self.seen), "era": self.era,
                "era_label": self.era_label, "words": [None if w is None else sorted(w) for w in self.words],
                "words_era": self.words_era,
                "actions": {
                    action: {"effective": [[*row(s, seen), _effect_data(seen.effect)]
                                           for s, seen in self.effective[action].items()],
                             "ineffective": [row(s, seen) for s, seen in self.ineffective.get(action, {}).items()]}
                    for action in self.effective}}
        with gzip.open(path, "wt") as f:
            json.dump(data, f)

    @classmethod
    def load(cls, path: Path) -> TransitionLog:
        log = cls()
        if not path.is_file():
            return log
        try:
            with gzip.open(path, "rt") as f:
                data = json.load(f)
            log.cap, log.era, log.era_label = data["cap"], data["era"], data["era_label"]
            log.words = [None if w is None else frozenset(w) for w in data["words"]]
            log.words_era = data["words_era"]
            log.conflicts.update(data["conflicts"])
            log.seen.update(data["seen"])
            for action, tables in data["actions"].items():
                log.effective[action] = OrderedDict((_state(s), Seen(_effect(e), n, era, words))
                                                    for s, n, (era, words), e in tables["effective"])
                log.ineffective[action] = OrderedDict((_state(s), Seen(None, n, era, words))
                                                      for s, n, (era, words) in tables["ineffective"])
                for seen in log.effective[action].values():
                    log.support[action, seen.effect] += seen.times
        except (OSError, ValueError, TypeError, KeyError) as err:
            raise KBAgentError(f"{path}: not a transition log ({err})") from None
        return log


def _state_data(state: State) -> list:
    return [sorted([a.predicate, *a.args] for a in state.atoms),
            sorted([r.fluent, *r.args, v] for r, v in state.values.items())]


def _state(data: list) -> State:
    return State(frozenset(Atom(a[0], tuple(a[1:])) for a in data[0]),
                 {FluentRef(v[0], tuple(v[1:-1])): v[-1] for v in data[1]})


def _effect_data(effect: Effect) -> list:
    adds, deletes, deltas = effect
    return [sorted([a.predicate, *a.args] for a in adds), sorted([a.predicate, *a.args] for a in deletes),
            [[r.fluent, *r.args, d] for r, d in deltas]]


def _effect(data: list) -> Effect:
    atoms = lambda rows: frozenset(Atom(a[0], tuple(a[1:])) for a in rows)  # noqa: E731
    return atoms(data[0]), atoms(data[1]), tuple((FluentRef(d[0], tuple(d[1:-1])), d[-1]) for d in data[2])


# --- rules ------------------------------------------------------------------------------

class _Era:
    """The era feature: which novelty a transition was seen in."""

    def __repr__(self) -> str:
        return "(era)"


ERA = _Era()


@dataclass(frozen=True)
class Condition:
    """An atom that is true (or false), or a count at least (or at most) a value."""

    feature: Atom | FluentRef | _Era
    test: str  # "true", "false", ">=", "<="
    value: float = 0

    def holds_now(self, era: int) -> bool:
        """For the era feature: whether the current era passes the test."""
        return era >= self.value if self.test == ">=" else era <= self.value

    def formula(self):
        if self.feature is ERA:
            raise ValueError("the era is not a fact of the KB: test it with holds_now")
        if self.test == "true":
            return self.feature
        if self.test == "false":
            return Not(self.feature)
        return Compare(self.test, self.feature, Num(_number(self.value)))

    def __str__(self) -> str:
        return f"(era {self.test} {self.value:g})" if self.feature is ERA else str(self.formula())


@dataclass(frozen=True)
class Rule:
    """When ``conditions`` hold, ``action`` has ``effect`` (seen ``support`` times)."""

    action: str
    conditions: tuple[Condition, ...]
    effect: Effect
    support: int

    def operator(self, name: str, provenance: str) -> Operator:
        adds, deletes, deltas = self.effect
        effects: list = [Delete(a) for a in sorted(deletes, key=str)] + [Add(a) for a in sorted(adds, key=str)]
        effects += [NumericEffect("increase" if d > 0 else "decrease", ref, Num(_number(abs(d))))
                    for ref, d in deltas]
        parts = tuple(c.formula() for c in self.conditions)
        pre = TRUE if not parts else parts[0] if len(parts) == 1 else And(parts)
        op = Operator(name, (), pre, tuple(effects), provenance=provenance)
        return op.with_meta(action=self.action, support=self.support)


def _number(value: float) -> int | float:
    return int(value) if float(value).is_integer() else float(value)


def operator_name(action: str, n: int) -> str:
    return f"observed_{re.sub(r'[^a-z0-9]+', '_', action.lower()).strip('_')}_{n}"


def learn_rules(log: TransitionLog, explained: Callable[[str, State, State], bool] | None = None,
                min_support: int = 3, actions: Iterable[str] | None = None) -> list[Rule]:
    """Rules for every deterministic action of the log (see the module docstring).

    ``explained(action, before, after)`` says whether the KB already predicts a transition;
    such transitions make no rule (they still count against other effects)."""
    rules = []
    for action in sorted(actions) if actions is not None else log.actions():
        effective = log.effective.get(action) or {}
        if not effective or not log.deterministic(action):
            continue
        table = {**effective, **(log.ineffective.get(action) or {})}
        states, seen = list(table), list(table.values())
        effects = [x.effect for x in seen]
        times = np.array([x.times for x in seen], dtype=np.float64)
        features = _Features(states, [x.era for x in seen], [log.unknown_then(x.words, x.era) for x in seen])
        by_effect: dict[Effect, list[int]] = {}
        for i, effect in enumerate(effects[:len(effective)]):
            by_effect.setdefault(effect, []).append(i)
        for effect, rows in sorted(by_effect.items(), key=lambda item: -len(item[1])):
            if times[rows].sum() < min_support or (explained is not None and all(
                    explained(action, states[i], _after(states[i], effect)) for i in rows[-10:])):
                continue  # too little evidence, or the KB already knows it (checked on the newest)
            positive = np.zeros(len(states), dtype=bool)
            positive[rows] = True
            negative = np.array([e != effect for e in effects])
            for conditions, covered in _cover(features, positive, negative, effect, times, min_support):
                if all(c.holds_now(log.era) for c in conditions if c.feature is ERA):  # else: outdated
                    rules.append(Rule(action, tuple(c for c in conditions if c.feature is not ERA), effect, covered))
    return rules


def _after(before: State, effect: Effect) -> State:
    adds, deletes, deltas = effect
    values = {ref: before.values.get(ref, 0) + d for ref, d in deltas}
    return before.with_changes(adds, deletes, values)


class _Features:
    """States as a matrix: one 0/1 column per atom, one column per fluent. A fluent a state
    has no value for (the KB did not know the entity then) is NaN, and no threshold holds on
    it: what was not observed cannot tell two outcomes apart, so an outcome from before a
    novelty that only the novelty's new entities would separate from a newer one yields."""

    def __init__(self, states: list[State], eras: list[int], unknown: list[frozenset[str]]):
        self.atoms = sorted({a for s in states for a in s.atoms}, key=str)
        self.fluents = sorted({r for s in states for r in s.values}, key=str)
        self.columns: list[Atom | FluentRef | _Era] = [*self.atoms, *self.fluents, ERA]
        index = {c: j for j, c in enumerate(self.columns)}
        self.x = np.zeros((len(states), len(self.columns)), dtype=np.float64)
        self.x[:, len(self.atoms):] = np.nan
        self.x[:, -1] = eras
        for i, names in enumerate(unknown):  # facts the KB had no words for when it saw the state
            for j, atom in enumerate(self.atoms) if names else ():
                if atom.predicate in names or names.intersection(atom.args):
                    self.x[i, j] = np.nan
        for i, s in enumerate(states):
            for a in s.atoms:
                self.x[i, index[a]] = 1.0
            for r, v in s.values.items():
                self.x[i, index[r]] = v
        self.index = index

    def candidates(self, rows: np.ndarray) -> list[tuple[Condition, np.ndarray, int]]:
        """Every condition over the columns, with the states it holds in, and a rank to break
        ties with: atoms first, then the era, then counts."""
        out = []
        for j, column in enumerate(self.columns):
            col = self.x[:, j]
            if isinstance(column, Atom):
                rank = 0 if len(column.args) == 1 else 1
                out += [(Condition(column, "true"), col == 1.0, rank), (Condition(column, "false"), col == 0.0, rank)]
                continue
            at_least, at_most = (2, 2) if column is ERA else (3, 4)
            for v in np.unique(col[rows & ~np.isnan(col)]):
                out += [(Condition(column, ">=", v), col >= v, at_least), (Condition(column, "<=", v), col <= v, at_most)]
        return out


def _cover(features: _Features, positive: np.ndarray, negative: np.ndarray, effect: Effect,
           times: np.ndarray, min_support: int) -> list[tuple[tuple[Condition, ...], int]]:
    """Sequential covering: rules until the positives are covered (or too few are left);
    support counts every time a state was seen."""
    rules = []
    uncovered = positive.copy()
    everywhere = np.ones(len(positive), dtype=bool)
    while times[uncovered].sum() >= min_support:
        required = [(cond, features.x[:, features.index[cond.feature]] >= cond.value) for cond in (
            Condition(ref, ">=", -delta) for ref, delta in effect[2] if delta < 0 and ref in features.index)]
        chosen: list[tuple[Condition, np.ndarray]] = []  # a count cannot go below zero: required
        holds = _all([m for _, m in required], everywhere)
        while (holds & negative).any():
            best = _best_condition(features, holds & uncovered, holds & negative)
            if best is None:
                break
            chosen.append(best)
            holds &= best[1]
        covered = holds & uncovered
        if (holds & negative).any() or times[covered].sum() < min_support:
            # what is left cannot be told apart from its counter-examples: no rule for it
            uncovered &= ~(covered if covered.any() else uncovered)
            continue
        chosen = _prune(required, chosen, negative, everywhere)
        rules.append((tuple(c for c, _ in required + chosen), int(times[covered].sum())))
        uncovered &= ~covered
    return rules


def _all(masks: list[np.ndarray], everywhere: np.ndarray) -> np.ndarray:
    out = everywhere.copy()
    for mask in masks:
        out &= mask
    return out


def _prune(required, chosen, negative: np.ndarray, everywhere: np.ndarray):
    """Drop the conditions a greedy step chose that the others made unneeded (the first
    choices exclude much, and later ones can make them redundant): most general first."""
    for item in list(chosen):
        rest = [m for c, m in required + chosen if c is not item[0]]
        if not (_all(rest, everywhere) & negative).any():
            chosen.remove(item)
    return chosen


def _best_condition(features: _Features, pos: np.ndarray, neg: np.ndarray):
    p0, n0 = pos.sum(), neg.sum()
    if p0 == 0:
        return None
    base = math.log2(p0 / (p0 + n0))
    best, best_key = None, None
    for cond, mask, rank in features.candidates(pos):
        p1, n1 = int((pos & mask).sum()), int((neg & mask).sum())
        if p1 == 0 or n1 == n0:
            continue
        gain = p1 * (math.log2(p1 / (p1 + n1)) - base)
        key = (round(gain, 9), -rank)
        if best_key is None or key > best_key:
            best, best_key = (cond, mask), key
    return best
