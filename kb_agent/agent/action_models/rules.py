"""Rules of what each env action does, learned from the transition log by sequential covering.

See :mod:`kb_agent.agent.action_models` for the method: per action and effect, the most
general conjunctions of atoms and count thresholds that hold wherever the action had that
effect and nowhere it had another, with eras and unknown words taken into account.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from typing import Callable, Iterable

import numpy as np

from kb_agent.agent.action_models.log import Effect, TransitionLog, after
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
                anchored: Iterable[str] = (), cautious: Iterable[str] = (), held: Iterable[str] = (),
                nothing: str = "", by_chance: Iterable[str] = ()) -> list[Rule]:
    """Rules for every deterministic action of the log (see the module docstring).

    ``explained(action, before, after)`` says whether the KB already predicts a transition;
    such transitions make no rule (they still count against other effects). An atom of an
    ``anchored`` predicate (what the agent faces) that held wherever a rule's outcome was
    seen joins its conditions, needed to tell the outcome apart or not: an action acts on
    what is faced, and a rule that fires facing anything is one the planner can apply
    without end (``extract_rubber`` anywhere: ENHSP searched for minutes). An atom of a
    ``cautious`` predicate (an entity state the novelty brought) false wherever a rule's
    outcome was seen joins its conditions too, negated: whether the new state blocks the
    action is unknown until the action is seen with it, and the safe guess is that it does
    (the pogo stick was only ever crafted at a table not on fire). N-SAM keeps every
    literal that held; here only the absent new ones: a new state required wherever it
    was seen (water drawn only while the table burned) is chance far more often, and a
    plan that must wait for it is one ENHSP may search minutes to rule out. An atom of a
    ``held`` predicate (what is selected) true wherever a rule's outcome was seen joins its
    conditions too, unless it holds ``nothing``: an action may use what is held, and the
    safe guess is that it does (a blast seen only with dynamite selected is not a blast
    with whatever is carried, as covering alone concluded from the bowl carried meanwhile);
    it costs a plan one select. An action in ``by_chance`` (seen to work and not from one
    state, and modelled by the KB) is learned from where it worked only: a miss tells nothing
    of when it works, the planner counts on the outcome it wants, and the agent replans on a
    miss, as FF-Replan does."""
    anchored, cautious = set(anchored), set(cautious)
    held = set(held)
    rules = []
    for action in sorted(actions) if actions is not None else log.actions():
        effective = log.effective.get(action) or {}
        chance = action in by_chance
        if not effective or not (chance or log.deterministic(action)):
            continue
        table = {**effective, **({} if chance else log.ineffective.get(action) or {})}
        states, seen = list(table), list(table.values())
        unknown = [log.unknown_then(x.words, x.era) for x in seen]
        effects = _read_again([x.effect for x in seen], unknown, [x.era for x in seen])
        times = np.array([x.times for x in seen], dtype=np.float64)
        features = _Features(states, [x.era for x in seen], unknown)
        by_effect: dict[Effect, list[int]] = {}
        for i, effect in enumerate(effects):
            if effect is not None:
                by_effect.setdefault(effect, []).append(i)
        for effect, rows in sorted(by_effect.items(), key=lambda item: -len(item[1])):
            if times[rows].sum() < min_support or (explained is not None and all(
                    explained(action, states[i], after(states[i], effect)) for i in rows[-10:])):
                continue  # too little evidence, or the KB already knows it (checked on the newest)
            negative = np.array([e != effect for e in effects])
            for group in _by_anchor(states, rows, anchored):
                if anchored and _outdated(group, effects, effect, states, seen, anchored, log.era):
                    continue
                positive = np.zeros(len(states), dtype=bool)
                positive[group] = True
                for conditions, covered in _cover(features, positive, negative, effect, times, min_support, anchored,
                                                  cautious, held, nothing):
                    if all(c.holds_now(log.era) for c in conditions if c.feature is ERA):  # else: outdated
                        rules.append(Rule(action, tuple(c for c in conditions if c.feature is not ERA), effect,
                                          covered))
    return rules


def _outdated(group: list[int], effects: list[Effect | None], effect: Effect, states: list[State], seen: list,
              anchored: set[str], era: int) -> bool:
    """Whether an outcome seen only before the current novelty is contradicted in it: the
    action, on the same faced thing, has had another effect since. The novelty is then the
    simplest explanation, and the old outcome is history (the blast that set no fire); else
    covering would tell the eras apart by a count that merely grew meanwhile. An action that
    did nothing since contradicts nothing: a new precondition explains it as well, and
    covering finds it (the pogo stick not crafted at a burning table is still crafted at
    one not on fire)."""
    if any(seen[i].era == era for i in group):
        return False
    anchor = _anchors(states[group[0]], anchored)
    return any(effects[j] is not None and effects[j] != effect and seen[j].era == era
               and _anchors(states[j], anchored) == anchor for j in range(len(states)))


def _anchors(state: State, anchored: set[str]) -> frozenset:
    return frozenset(a for a in state.atoms if a.predicate in anchored)


def _read_again(effects: list[Effect | None], unknown: list[frozenset[str]], eras: list[int]) -> list[Effect | None]:
    """Outcomes seen before the KB had words for some things showed only the part of them
    it could name (the blast's fire, latex from a tap, went unseen). Where an outcome seen
    in the same era with every word known is that part plus changes to those things, the
    row is read as that outcome (the most seen one, if several fit): else the part seen
    would need a rule of its own, and covering would invent a condition to tell it apart."""
    full = Counter((e, era) for e, era, names in zip(effects, eras, unknown) if e is not None and not names)
    out = list(effects)
    for i, names in enumerate(unknown):
        if not names:
            continue
        seen_part = _visible(effects[i], names)
        fits = [(n, str(e)) for (e, era), n in full.items() if era == eras[i] and e != effects[i]
                and _visible(e, names) == seen_part]
        if fits:
            out[i] = next(e for (e, era), n in full.items() if (n, str(e)) == max(fits) and era == eras[i])
    return out


def _visible(effect: Effect | None, names: frozenset[str]) -> tuple:
    """The part of an effect that does not mention ``names``."""
    def hidden(args) -> bool:
        return bool(names.intersection(args))
    adds, deletes, deltas = effect or (frozenset(), frozenset(), ())
    return (frozenset(a for a in adds if a.predicate not in names and not hidden(a.args)),
            frozenset(a for a in deletes if a.predicate not in names and not hidden(a.args)),
            tuple((r, d) for r, d in deltas if r.fluent not in names and not hidden(r.args)))


def _by_anchor(states: list[State], rows: list[int], anchored: set[str]) -> list[list[int]]:
    """``rows`` grouped by the atoms of anchored predicates their states hold (one group
    when there are none): an outcome seen facing a tree and facing a pine makes two rules,
    each facing its own."""
    groups: dict[frozenset, list[int]] = {}
    for i in rows:
        groups.setdefault(_anchors(states[i], anchored), []).append(i)
    return [groups[k] for k in sorted(groups, key=lambda k: sorted(map(str, k)))]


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
           times: np.ndarray, min_support: int, anchored: set[str] = frozenset(),
           cautious: set[str] = frozenset(), held: set[str] = frozenset(),
           nothing: str = "") -> list[tuple[tuple[Condition, ...], int]]:
    """Sequential covering: rules until the positives are covered (or too few are left);
    support counts every time a state was seen."""
    rules = []
    uncovered = positive.copy()
    everywhere = np.ones(len(positive), dtype=bool)
    while times[uncovered].sum() >= min_support:
        required = _implied(features, effect)
        required += [c for c in _anchored(features, uncovered, anchored) if c[0] not in dict(required)]
        chosen: list[tuple[Condition, np.ndarray]] = []
        holds = _all([m for _, m in required], everywhere)
        while (holds & negative).any():
            best = _best_condition(features, holds & uncovered, holds & negative, _touched(effect))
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


def _implied(features: _Features, effect: Effect) -> list[tuple[Condition, np.ndarray]]:
    """The conditions an effect itself implies held wherever it was seen, with where they
    hold: a deleted atom was true, an added one false, a count that fell by d was >= d.
    Every rule for the effect carries them (a rule without them predicts the effect where it
    cannot happen, e.g. ``blast`` taking ore from a cell the agent does not face)."""
    return [(cond, features.mask(cond)) for cond in implied_conditions(effect) if cond.feature in features.index]


def implied_conditions(effect: Effect) -> list[Condition]:
    """What an effect implies held before it: each deleted atom, the absence of each added
    one, and at least as much of each count as fell."""
    adds, deletes, deltas = effect
    conditions = [Condition(a, "true") for a in sorted(deletes, key=str)]
    conditions += [Condition(a, "false") for a in sorted(adds, key=str)]
    return conditions + [Condition(ref, ">=", -d) for ref, d in deltas if d < 0]


def _anchored(features: _Features, rows: np.ndarray, anchored: set[str]) -> list[tuple[Condition, np.ndarray]]:
    """The atoms of anchored predicates (what is faced) true in every one of ``rows``: part
    of the rule from the start, so that covering tells outcomes apart among the states that
    face the same thing (not by what is held while facing another)."""
    out = []
    for atom in features.atoms:
        if atom.predicate in anchored and (features.x[rows, features.index[atom]] == 1.0).all():
            cond = Condition(atom, "true")
            out.append((cond, features.mask(cond)))
    return out


def _always(features: _Features, rows: np.ndarray, predicates: set[str], test: str,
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
    preconditions are mostly about what it uses: the blast that takes the last dynamite
    differs from the one before by the dynamite, not by the water carried meanwhile)."""
    adds, deletes, deltas = effect
    return {*adds, *deletes, *(ref for ref, _ in deltas)}


def _best_condition(features: _Features, pos: np.ndarray, neg: np.ndarray, touched: set = frozenset()):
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
        key = (round(gain, 9), -rank, cond.feature in touched)
        if best_key is None or key > best_key:
            best, best_key = (cond, mask), key
    return best
