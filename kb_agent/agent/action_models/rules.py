"""Rules of what each env action does, learned from the transition log by sequential covering.

See :mod:`kb_agent.agent.action_models` for the method: per action and effect, the most
general conjunctions of atoms and count thresholds that hold wherever the action had that
effect and nowhere it had another, with eras and unknown words taken into account.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

from kb_agent.agent.action_models.log import Effect, TransitionLog
from kb_agent.kb import TRUE, Add, And, Atom, Compare, Delete, FluentRef, Not, Num, NumericEffect, Operator, Provenance, State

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

    def operator(self, name: str, provenance: Provenance) -> Operator:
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


def operator_base(action: str) -> str:
    """The name observed operators of an env action are numbered from: ``observed_approach_axe``."""
    return f"observed_{re.sub(r'[^a-z0-9]+', '_', action.lower()).strip('_')}"


def learn_rules(log: TransitionLog, explained: Callable[[str, State, State], bool] | None = None,
                min_support: int = 3, actions: Iterable[str] | None = None,
                anchored: Iterable[str] = ()) -> list[Rule]:
    """Rules for every deterministic action of the log (see the module docstring).

    ``explained(action, before, after)`` says whether the KB already predicts a transition;
    such transitions make no rule (they still count against other effects). An atom of an
    ``anchored`` predicate (what the agent faces) that held wherever a rule's outcome was
    seen joins its conditions, needed to tell the outcome apart or not: an action acts on
    what is faced, and a rule that fires facing anything is one the planner can apply
    without end (``extract_rubber`` anywhere: ENHSP searched for minutes)."""
    anchored = set(anchored)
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
            negative = np.array([e != effect for e in effects])
            for group in _by_anchor(states, rows, anchored):
                positive = np.zeros(len(states), dtype=bool)
                positive[group] = True
                for conditions, covered in _cover(features, positive, negative, effect, times, min_support, anchored):
                    if all(c.holds_now(log.era) for c in conditions if c.feature is ERA):  # else: outdated
                        rules.append(Rule(action, tuple(c for c in conditions if c.feature is not ERA), effect,
                                          covered))
    return rules


def _by_anchor(states: list[State], rows: list[int], anchored: set[str]) -> list[list[int]]:
    """``rows`` grouped by the atoms of anchored predicates their states hold (one group
    when there are none): an outcome seen facing a tree and facing a pine makes two rules,
    each facing its own."""
    groups: dict[frozenset, list[int]] = {}
    for i in rows:
        groups.setdefault(frozenset(a for a in states[i].atoms if a.predicate in anchored), []).append(i)
    return [groups[k] for k in sorted(groups, key=lambda k: sorted(map(str, k)))]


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

    def mask(self, cond: Condition) -> np.ndarray:
        """The states ``cond`` holds in (an unknown value passes no test)."""
        col = self.x[:, self.index[cond.feature]]
        if cond.test == "true":
            return col == 1.0
        if cond.test == "false":
            return col == 0.0
        return col >= cond.value if cond.test == ">=" else col <= cond.value

    def candidates(self, rows: np.ndarray) -> list[tuple[Condition, np.ndarray, float]]:
        """Every condition over the columns, with the states it holds in, and a rank to break
        ties with: atoms first (an atom that holds before one that does not: preconditions
        say what must be there far more often than what must not), then the era, then counts."""
        out = []
        for j, column in enumerate(self.columns):
            col = self.x[:, j]
            if isinstance(column, Atom):
                rank = 0 if len(column.args) == 1 else 1
                out += [(Condition(column, "true"), col == 1.0, rank),
                        (Condition(column, "false"), col == 0.0, rank + 0.5)]
                continue
            at_least, at_most = (2, 2) if column is ERA else (3, 4)
            for v in np.unique(col[rows & ~np.isnan(col)]):
                out += [(Condition(column, ">=", v), col >= v, at_least), (Condition(column, "<=", v), col <= v, at_most)]
        return out


def _cover(features: _Features, positive: np.ndarray, negative: np.ndarray, effect: Effect,
           times: np.ndarray, min_support: int, anchored: set[str] = frozenset()) -> list[tuple[tuple[Condition, ...], int]]:
    """Sequential covering: rules until the positives are covered (or too few are left);
    support counts every time a state was seen."""
    rules = []
    uncovered = positive.copy()
    everywhere = np.ones(len(positive), dtype=bool)
    while times[uncovered].sum() >= min_support:
        required = _implied(features, effect)
        chosen: list[tuple[Condition, np.ndarray]] = []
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
        conditions = [c for c, _ in required + chosen]
        conditions += [Condition(atom, "true") for atom in features.atoms if atom.predicate in anchored
                       and Condition(atom, "true") not in conditions
                       and (features.x[covered, features.index[atom]] == 1.0).all()]
        rules.append((tuple(conditions), int(times[covered].sum())))
        uncovered &= ~covered
    return rules


def _implied(features: _Features, effect: Effect) -> list[tuple[Condition, np.ndarray]]:
    """The conditions an effect itself implies held wherever it was seen, with where they
    hold: a deleted atom was true, an added one false, a count that fell by d was >= d.
    Every rule for the effect carries them (a rule without them predicts the effect where it
    cannot happen, e.g. ``blast`` taking ore from a cell the agent does not face)."""
    adds, deletes, deltas = effect
    conditions = [Condition(a, "true") for a in sorted(deletes, key=str)]
    conditions += [Condition(a, "false") for a in sorted(adds, key=str)]
    conditions += [Condition(ref, ">=", -d) for ref, d in deltas if d < 0]
    return [(cond, features.mask(cond)) for cond in conditions if cond.feature in features.index]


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
