"""Rules of what each env action does, learned from the transition log by sequential covering.

See :mod:`kb_agent.agent.action_models` for the method: per action and effect, the most
general conjunctions of atoms and count thresholds that hold wherever the action had that
effect and nowhere it had another, with eras and unknown words taken into account.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from kb_agent.agent.action_models.covering import (
    ERA, Condition, Features, cover, implied_conditions, number, suspect_condition,
)
from kb_agent.agent.action_models.log import Effect, TransitionLog, after
from kb_agent.kb import (
    TRUE,
    Add,
    And,
    Delete,
    Num,
    NumericEffect,
    Operator,
    Provenance,
    State,
)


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
        effects += [NumericEffect("increase" if d > 0 else "decrease", ref, Num(number(abs(d))))
                    for ref, d in deltas]
        parts = tuple(c.formula() for c in self.conditions)
        pre = TRUE if not parts else parts[0] if len(parts) == 1 else And(parts)
        op = Operator(name, (), pre, tuple(effects), provenance=provenance)
        return op.with_meta(action=self.action, support=self.support)


def operator_base(action: str) -> str:
    """The name observed operators of an env action are numbered from: ``observed_approach_x``
    for ``approach X``."""
    return f"observed_{re.sub(r'[^a-z0-9]+', '_', action.lower()).strip('_')}"


def learn_rules(log: TransitionLog, explained: Callable[[str, State, State], bool] | None = None,
                min_support: int = 3, actions: Iterable[str] | None = None,
                anchored: Iterable[str] = (), cautious: Iterable[str] = (), held: Iterable[str] = (),
                nothing: str = "", by_chance: Iterable[str] = (),
                suspected: Mapping[str, Condition] | None = None, presence: Iterable[str] = ()) -> list[Rule]:
    """Rules for every deterministic action of the log (see the module docstring).

    ``explained(action, before, after)`` says whether the KB already predicts a transition;
    such transitions make no rule (they still count against other effects). An atom of an
    ``anchored`` predicate (what the agent faces) that held wherever a rule's outcome was
    seen joins its conditions, needed to tell the outcome apart or not: an action acts on
    what is faced, and a rule that fires facing anything is one the planner can apply
    without end. An atom of a ``cautious`` predicate (an entity state the novelty brought)
    false wherever a rule's outcome was seen joins its conditions too, negated: whether the
    new state blocks the action is unknown until the action is seen with it, and the safe
    guess is that it does. N-SAM keeps every literal that held; here only the absent new
    ones: a new state that merely happened to hold wherever an outcome was seen is chance far
    more often than a requirement, and a plan that must wait for it is one the planner may
    search long to rule out. An atom of a ``held`` predicate (what is selected) true wherever
    a rule's outcome was seen joins its conditions too, unless it holds ``nothing``: an
    action may use what is held, and the safe guess is that it does, rather than an item
    covering happens to find carried meanwhile; it costs a plan one select. The cases that
    set these rules: docs/decisions/evidence.md. An action in ``by_chance`` (seen to work and not from one
    state, and modelled by the KB) is learned from where it worked and where it was blocked
    (missed more often than its luck allows, :mod:`kb_agent.agent.luck`) only: a miss tells
    nothing of when it works, the planner counts on the outcome it wants, and the agent
    replans on a miss, as FF-Replan does. A state it was blocked in differs from those it
    worked in by what the KB cannot see (a target behind an obstacle the KB does not place),
    and covering finds what else sets them apart that the KB can say (the obstacle still
    there); an action's ``suspected`` condition (:func:`suspicions`) comes first in every rule. A
    count of a ``presence`` fluent (the world's counts of entity types on the map) is tested
    only for being there or not, even where the action changes it: its amount is the map's,
    and a threshold on it tells apart the maps the states were seen on, which the next map
    contradicts."""
    anchored, cautious = set(anchored), set(cautious)
    held = set(held)
    rules = []
    for action in sorted(actions) if actions is not None else log.actions():
        effective = log.effective.get(action) or {}
        chance = action in by_chance
        if not effective or not (chance or log.deterministic(action)):
            continue
        blocked = {state: seen for state, seen in log.blocked.get(action, {}).items() if seen.era == log.era}
        table = {**effective, **(blocked if chance else log.ineffective.get(action) or {})}
        states, seen = list(table), list(table.values())
        unknown = [log.unknown_then(x.words, x.era) for x in seen]
        effects = _read_again([x.effect for x in seen], unknown, [x.era for x in seen])
        times = np.array([x.times for x in seen], dtype=np.float64)
        features = Features(states, [x.era for x in seen], unknown)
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
                for conditions, covered in cover(features, positive, negative, effect, times, min_support, anchored,
                                                  cautious, held, nothing, (suspected or {}).get(action),
                                                  presence):
                    if all(c.holds_now(log.era) for c in conditions if c.feature is ERA):  # else: outdated
                        rules.append(Rule(action, tuple(c for c in conditions if c.feature is not ERA), effect,
                                          covered))
    return rules


def suspicions(log: TransitionLog, by_chance: Iterable[str], suspects: set,
               families: Mapping[str, str],
               foreseen: Callable[[str, State], bool] | None = None) -> dict[str, Condition]:
    """Per env action, the condition its rules start from, if any: the suspect's presence
    test (:func:`covering.suspect_condition`) that held where the action worked and nowhere
    it failed in this novelty: for a chance action, where it was blocked; for another, where
    it did nothing (and its effect could have come: an approach of what is already faced is
    no failure). The states it worked in with the suspect otherwise are left out, as luck:
    a target reached with the suspect present on one map and missed with it present on
    another differs by what the KB cannot see, and is reached with the suspect gone.
    Only actions of a family (``families``: action -> the lifted operator that carries it
    out, ``approach {to}``) are suspected: such an action acts where its target is, which
    the KB's facts do not hold; an action of its own acts on what is faced and held, which
    they do, and covering finds it (``(holding X)``, not X gone from the map). The other
    actions of its family take the same, but those naming the suspect's entity (``approach
    S``: how the suspect itself is reached). What blocked one member of the family is the
    safe guess for all of them: a target behind the suspect is reached after the suspect is
    removed, not missed on the way. A failure the KB ``foreseen`` (action, state) is no
    evidence either way: it did nothing as the KB's own operator says it would, and counting
    such misses would make whatever stood on the map then the reason they failed (the case:
    docs/decisions/evidence.md)."""
    found: dict[str, Condition] = {}
    chance = set(by_chance)
    for action in log.actions():
        if not families.get(action):
            continue  # a lifted operator's action only: where its outcome hangs on what the KB cannot see
        effective = log.effective.get(action) or {}
        failed = (log.blocked if action in chance else log.ineffective).get(action) or {}
        failed = {state: seen for state, seen in failed.items() if seen.era == log.era and state not in effective
                  and not (foreseen is not None and foreseen(action, state))}
        if not effective or not failed:
            continue
        table = {**effective, **failed}
        states = list(table)
        features = Features(states, [table[s].era for s in states],
                            [log.unknown_then(table[s].words, table[s].era) for s in states])
        positive = np.arange(len(states)) < len(effective)
        now = np.array([table[s].era == log.era for s in states])  # the novelty's evidence: before
        # it the new entity was nowhere, and a world without it says nothing of removing it
        could = np.zeros(len(states), dtype=bool)  # where what some effect it had made was not there yet
        for effect in {seen.effect for seen in effective.values()}:
            could |= np.all([features.mask(c) for c in implied_conditions(effect)
                             if c.feature in features.index and c.test != "true"]
                            or [np.ones(len(states), dtype=bool)], axis=0)
        condition = suspect_condition(features, positive & now, ~positive & could, suspects)
        if condition is not None:
            found[action] = condition
    for action, condition in list(found.items()):
        entity = condition.feature.args[0]
        for other in log.actions():
            if families.get(other) == families[action] and entity not in other.split():
                found.setdefault(other, condition)
    return found


def _outdated(group: list[int], effects: list[Effect | None], effect: Effect, states: list[State], seen: list,
              anchored: set[str], era: int) -> bool:
    """Whether an outcome seen only before the current novelty is contradicted in it: the
    action, on the same faced thing, has had another effect since. The novelty is then the
    simplest explanation, and the old outcome is history (an effect the novelty added to the
    action was absent before it); else covering would tell the eras apart by a count that
    merely grew meanwhile. An action that did nothing since contradicts nothing: a new
    precondition explains it as well, and covering finds it (the action blocked by a new
    entity state still works without that state)."""
    if any(seen[i].era == era for i in group):
        return False
    anchor = _anchors(states[group[0]], anchored)
    return any(effects[j] is not None and effects[j] != effect and seen[j].era == era
               and _anchors(states[j], anchored) == anchor for j in range(len(states)))


def _anchors(state: State, anchored: set[str]) -> frozenset:
    return frozenset(a for a in state.atoms if a.predicate in anchored)


def _read_again(effects: list[Effect | None], unknown: list[frozenset[str]], eras: list[int]) -> list[Effect | None]:
    """Outcomes seen before the KB had words for some things showed only the part of them
    it could name (a new entity state it set, a new item it gave, went unseen). Where an outcome seen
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
    when there are none): an outcome seen facing X and facing Y makes two rules, each
    facing its own."""
    groups: dict[frozenset, list[int]] = {}
    for i in rows:
        groups.setdefault(_anchors(states[i], anchored), []).append(i)
    return [groups[k] for k in sorted(groups, key=lambda k: sorted(map(str, k)))]


__all__ = ["ERA", "Condition", "Rule", "implied_conditions", "learn_rules", "operator_base", "suspicions"]
