"""Sequential covering over a transition table: the conditions of a rule, and how they are found.

States become a matrix (:class:`Features`); :func:`cover` finds, for one effect, the most general
conjunctions of atoms and count thresholds that hold where it was seen and nowhere another
outcome was (CN2 / FOIL style, ties to the atoms the effect touches), then adds the safe
guesses the caller asks for (what was always faced, held, or without a new state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from kb_agent.agent.action_models.log import Effect
from kb_agent.kb import Atom, Compare, FluentRef, Not, Num, State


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
        return Compare(self.test, self.feature, Num(number(self.value)))

    def __str__(self) -> str:
        return f"(era {self.test} {self.value:g})" if self.feature is ERA else str(self.formula())


def number(value: float) -> int | float:
    return int(value) if float(value).is_integer() else float(value)


class Features:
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
        """The states ``cond`` holds in (an unknown value passes no test, and a feature no
        state has a value for is unknown in all of them)."""
        if cond.feature not in self.index:
            return np.zeros(len(self.x), dtype=bool)
        col = self.x[:, self.index[cond.feature]]
        if cond.test == "true":
            return col == 1.0
        if cond.test == "false":
            return col == 0.0
        return col >= cond.value if cond.test == ">=" else col <= cond.value

    def candidates(self, rows: np.ndarray, presence: set = frozenset()) -> list[tuple[Condition, np.ndarray, float]]:
        """Every condition over the columns, with the states it holds in, and a rank that
        orders ties: atoms first (an atom that holds before one that does not: preconditions
        say what must be there far more often than what must not), then the era, then counts.
        A count in ``presence`` is tested only for being there at all (>= 1) or not (<= 0)."""
        out = []
        for j, column in enumerate(self.columns):
            col = self.x[:, j]
            if isinstance(column, Atom):
                rank = 0 if len(column.args) == 1 else 1
                out += [(Condition(column, "true"), col == 1.0, rank),
                        (Condition(column, "false"), col == 0.0, rank + 0.5)]
                continue
            at_least, at_most = (2, 2) if column is ERA else (3, 4)
            if column in presence:
                out += [(Condition(column, ">=", 1), col >= 1, at_least), (Condition(column, "<=", 0), col <= 0, at_most)]
                continue
            for v in np.unique(col[rows & ~np.isnan(col)]):
                out += [(Condition(column, ">=", v), col >= v, at_least), (Condition(column, "<=", v), col <= v, at_most)]
        return out


def cover(features: Features, positive: np.ndarray, negative: np.ndarray, effect: Effect,
           times: np.ndarray, min_support: int, anchored: set[str] = frozenset(),
           cautious: set[str] = frozenset(), held: set[str] = frozenset(),
           nothing: str = "", suspected: Condition | None = None,
           presence: Iterable[str] = ()) -> list[tuple[tuple[Condition, ...], int]]:
    """Sequential covering: rules until the positives are covered (or too few are left);
    support counts every time a state was seen. A count the effect does not change is
    tested only for being there or not: thresholds are for what an action uses up or makes
    (n units of an item), while a threshold on another count tells states apart by the map
    they were seen on (how many free cells, how many of a resource left), which the next map
    contradicts; so is every count of a ``presence`` fluent, changed or not. A ``suspected``
    condition (:func:`suspect_condition`) is every rule's first, and the positives without it
    are left out."""
    rules = []
    presence = set(presence)
    untouched = {c for c in features.fluents if c not in _touched(effect) or c.fluent in presence}
    uncovered = positive.copy()
    everywhere = np.ones(len(positive), dtype=bool)
    suspicion = [(suspected, features.mask(suspected))] if suspected is not None else []
    for _, mask in suspicion:
        uncovered &= mask
    while times[uncovered].sum() >= min_support:
        required = _implied(features, effect) + suspicion
        required += [c for c in _anchored(features, uncovered, anchored) if c[0] not in dict(required)]
        chosen: list[tuple[Condition, np.ndarray]] = []
        holds = _all([m for _, m in required], everywhere)
        while (holds & negative).any():
            best = _best_condition(features, holds & uncovered, holds & negative, _touched(effect), untouched)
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
        conditions += [c for c in _always(features, covered, cautious, "false") if c not in conditions]
        conditions += [c for c in _always(features, covered, held, "true", nothing) if c not in conditions]
        rules.append((tuple(conditions), int(times[covered].sum())))
        uncovered &= ~covered
    return rules


def suspect_condition(features: Features, positive: np.ndarray, negative: np.ndarray, suspects: set) -> Condition | None:
    """The presence test of a suspect that holds in the most positives and in no negative,
    or None. A chance action blocked where the KB cannot say why (a target behind an
    obstacle the KB's facts do not place) worked there on other maps too, so covering alone
    tells the blocked states from the others by marks of the map (what happens to be
    carried). The novelty's new things are the first suspects: where the action never missed
    with a new entity gone (the obstacle removed), that is its rule, and the states it worked in with the entity
    there are luck the KB cannot tell apart from a block. (A count unknown then, NaN,
    passes neither test.)"""
    best = None
    for column in sorted(set(suspects) & set(features.fluents), key=str):
        col = features.x[:, features.index[column]]
        for cond, mask in ((Condition(column, "<=", 0), col <= 0), (Condition(column, ">=", 1), col >= 1)):
            hits = int((positive & mask).sum())
            if hits and not (negative & mask).any() and (best is None or hits > best[0]):
                best = hits, cond
    return None if best is None else best[1]


def _implied(features: Features, effect: Effect) -> list[tuple[Condition, np.ndarray]]:
    """The conditions an effect itself implies held wherever it was seen, with where they
    hold: a deleted atom was true, an added one false, a count that fell by d was >= d.
    Every rule for the effect carries them (a rule without them predicts the effect where it
    cannot happen, e.g. an action taking an entity from a cell the agent does not face)."""
    return [(cond, features.mask(cond)) for cond in implied_conditions(effect) if cond.feature in features.index]


def implied_conditions(effect: Effect) -> list[Condition]:
    """What an effect implies held before it: each deleted atom, the absence of each added
    one, and at least as much of each count as fell."""
    adds, deletes, deltas = effect
    conditions = [Condition(a, "true") for a in sorted(deletes, key=str)]
    conditions += [Condition(a, "false") for a in sorted(adds, key=str)]
    return conditions + [Condition(ref, ">=", -d) for ref, d in deltas if d < 0]


def _anchored(features: Features, rows: np.ndarray, anchored: set[str]) -> list[tuple[Condition, np.ndarray]]:
    """The atoms of anchored predicates (what is faced) true in every one of ``rows``: part
    of the rule from the start, so that covering tells outcomes apart among the states that
    face the same thing (not by what is held while facing another)."""
    out = []
    for atom in features.atoms:
        if atom.predicate in anchored and (features.x[rows, features.index[atom]] == 1.0).all():
            cond = Condition(atom, "true")
            out.append((cond, features.mask(cond)))
    return out


def _always(features: Features, rows: np.ndarray, predicates: set[str], test: str,
            nothing: str = "") -> list[Condition]:
    """The atoms of ``predicates`` (not of ``nothing``) known ``test`` ("true" or "false") in
    every one of ``rows``, as conditions."""
    value = 1.0 if test == "true" else 0.0
    return [Condition(atom, test) for atom in features.atoms
            if atom.predicate in predicates and not (nothing and nothing in atom.args)
            and (features.x[rows, features.index[atom]] == value).all()]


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


def _touched(effect: Effect) -> set:
    """The atoms and fluents an effect changes: conditions on them win ties (an action's
    preconditions are mostly about what it uses: the use that takes the last unit of an
    item differs from the one before by that item, not by whatever else was carried
    meanwhile)."""
    adds, deletes, deltas = effect
    return {*adds, *deletes, *(ref for ref, _ in deltas)}


def _best_condition(features: Features, pos: np.ndarray, neg: np.ndarray, touched: set = frozenset(),
                    presence: set = frozenset()):
    p0, n0 = pos.sum(), neg.sum()
    if p0 == 0:
        return None
    base = math.log2(p0 / (p0 + n0))
    best, best_key = None, None
    for cond, mask, rank in features.candidates(pos, presence):
        p1, n1 = int((pos & mask).sum()), int((neg & mask).sum())
        if p1 == 0 or n1 == n0:
            continue
        gain = p1 * (math.log2(p1 / (p1 + n1)) - base)
        key = (round(gain, 9), -rank, cond.feature in touched)
        if best_key is None or key > best_key:
            best, best_key = (cond, mask), key
    return best
