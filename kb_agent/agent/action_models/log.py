"""The transition log: every env step the agent takes, in the KB's terms, per env action.

Each start state of an action is kept once, with the newest outcome from it, how often that
outcome was seen, the era (novelty) and the vocabulary (the KB's words) it was seen in; it
is saved beside a written domain so a resumed run learns from all it saw.
"""

from __future__ import annotations

import gzip
import math
import json
import zlib
from collections import Counter, OrderedDict
from dataclasses import dataclass
from pathlib import Path

from kb_agent.errors import KBAgentError
from kb_agent.files import read_gzip
from kb_agent.kb import Atom, FluentRef, KnowledgeBase, State

# (atoms added, atoms deleted, numeric changes); None: the KB state did not change
Effect = tuple[frozenset[Atom], frozenset[Atom], tuple[tuple[FluentRef, float], ...]]


def effect_of(before: State, after: State) -> Effect | None:
    deltas = tuple(sorted(((ref, after.values[ref] - before.values.get(ref, 0)) for ref in after.values
                           if after.values[ref] != before.values.get(ref, 0)), key=lambda x: str(x[0])))
    adds, deletes = after.atoms - before.atoms, before.atoms - after.atoms
    if not (adds or deletes or deltas):
        return None
    return frozenset(adds), frozenset(deletes), deltas


def after(before: State, effect: Effect) -> State:
    """The state an effect leads to from ``before`` (the inverse of :func:`effect_of`)."""
    adds, deletes, deltas = effect
    values = {ref: before.values.get(ref, 0) + d for ref, d in deltas}
    return before.with_changes(adds, deletes, values)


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
        self.chance: set[str] = set()  # actions seen with two outcomes from one state in one era
        # states a chance action missed from more often than its luck allows (blocked there by
        # what the state does not say), with the era and vocabulary they were seen in
        self.blocked: dict[str, OrderedDict[State, Seen]] = {}
        self.seen: Counter[str] = Counter()
        self.support: Counter[tuple[str, Effect]] = Counter()  # how often each effect was seen
        self.era, self.era_label = 0, ""
        self.words: list[frozenset[str] | None] = [None]  # vocabularies (None: everything)
        self.words_era: list[int] = [0]  # the era each vocabulary began in
        self.peak: dict = {}  # FluentRef -> the largest value seen in any state, in any era

    def follow(self, kb: KnowledgeBase) -> None:
        """Describe the states seen from now on in the KB's words as they are now."""
        self.set_words([*kb.predicates, *kb.entities])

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

    def _peaks(self, state: State) -> None:
        for ref, value in state.values.items():
            if value > self.peak.get(ref, -math.inf):
                self.peak[ref] = value

    def add(self, action: str, before: State, after: State) -> None:
        self._peaks(before)
        self._peaks(after)
        effect = effect_of(before, after)
        self.seen[action] += 1
        effective = self.effective.setdefault(action, OrderedDict())
        ineffective = self.ineffective.setdefault(action, OrderedDict())
        old = effective.get(before) or ineffective.get(before)
        if effect is not None:
            self.support[action, effect] += 1
            self.blocked.get(action, {}).pop(before, None)  # it works from there after all: luck
        if old is not None and old.effect == effect:
            old.times += 1
            old.era, old.words = self.era, len(self.words) - 1
            return
        if old is not None:
            self.conflicts[action] += 1
            if old.era == self.era:
                self.chance.add(action)
            effective.pop(before, None)
            ineffective.pop(before, None)
        table = effective if effect is not None else ineffective
        table[before] = Seen(effect, 1, self.era, len(self.words) - 1)
        if len(table) > self.cap:
            table.popitem(last=False)

    def block(self, action: str, before: State) -> None:
        """``action`` missed from ``before`` too often for luck: a chance action is learned from
        where it worked and from where it was blocked."""
        self.blocked.setdefault(action, OrderedDict())[before] = Seen(None, 1, self.era, len(self.words) - 1)

    def classes(self, min_support: int = 3) -> int:
        """How many (action, effect) pairs have been seen from ``min_support`` states: when it
        grows, there is something new to plan with."""
        return sum(1 for n in self.support.values() if n >= min_support)

    def actions(self) -> list[str]:
        return sorted(self.effective)

    def outcome(self, action: str, before: State) -> State | None:
        """The state ``action`` led to from ``before`` in the current era (None: not seen
        there, its outcomes are chance, or it was seen before the KB had a name its outcome
        may have changed, e.g. a state an entity took on)."""
        seen = self.effective.get(action, {}).get(before) or self.ineffective.get(action, {}).get(before)
        if seen is None or seen.era != self.era or action in self.chance or self.unknown_then(seen.words, seen.era):
            return None
        return before if seen.effect is None else after(before, seen.effect)

    def tried(self, action: str) -> list[State]:
        """The states ``action`` was taken from in the current era, with an effect or without."""
        return [state for table in (self.effective.get(action, {}), self.ineffective.get(action, {}))
                for state, seen in table.items() if seen.era == self.era]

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
            return [state.to_data(), seen.times, [seen.era, seen.words]]
        data = {"cap": self.cap, "conflicts": dict(self.conflicts), "chance": sorted(self.chance),
                "seen": dict(self.seen), "era": self.era,
                "era_label": self.era_label, "words": [None if w is None else sorted(w) for w in self.words],
                "words_era": self.words_era,
                "actions": {
                    action: {"effective": [[*row(s, seen), _effect_data(seen.effect)]
                                           for s, seen in self.effective[action].items()],
                             "ineffective": [row(s, seen) for s, seen in self.ineffective.get(action, {}).items()]}
                    for action in self.effective},
                "blocked": {action: [row(s, seen) for s, seen in table.items()] for action, table in self.blocked.items()},
                "peak": sorted([ref.fluent, *ref.args, v] for ref, v in self.peak.items())}
        with gzip.open(path, "wt") as f:
            json.dump(data, f)

    @classmethod
    def load(cls, path: Path) -> TransitionLog:
        log = cls()
        if not path.is_file():
            return log
        try:
            data = json.loads(read_gzip(path))  # in chunks, up to a limit: a small file may expand without end
            log.cap, log.era, log.era_label = data["cap"], data["era"], data["era_label"]
            log.words = [None if w is None else frozenset(w) for w in data["words"]]
            log.words_era = data["words_era"]
            log.conflicts.update(data["conflicts"])
            log.chance = set(data.get("chance", ()))
            log.seen.update(data["seen"])
            for action, tables in data["actions"].items():
                log.effective[action] = OrderedDict((State.from_data(s), Seen(_effect(e), n, era, words))
                                                    for s, n, (era, words), e in tables["effective"])
                log.ineffective[action] = OrderedDict((State.from_data(s), Seen(None, n, era, words))
                                                      for s, n, (era, words) in tables["ineffective"])
                for seen in log.effective[action].values():
                    log.support[action, seen.effect] += seen.times
            if "peak" in data:  # what was seen, states the cap let go included
                log.peak = {FluentRef(v[0], tuple(v[1:-1])): v[-1] for v in data["peak"]}
            else:  # an older file: what its states show
                for table in (*log.effective.values(), *log.ineffective.values()):
                    for state, seen in table.items():
                        log._peaks(state)
                        if seen.effect is not None:
                            log._peaks(after(state, seen.effect))
            for action, rows in data.get("blocked", {}).items():
                log.blocked[action] = OrderedDict((State.from_data(s), Seen(None, n, era, words))
                                                  for s, n, (era, words) in rows)
        except (OSError, EOFError, zlib.error, ValueError, TypeError, KeyError) as err:
            raise KBAgentError(f"{path}: not a transition log ({err})") from None
        return log


def _effect_data(effect: Effect) -> list:
    adds, deletes, deltas = effect
    return [sorted([a.predicate, *a.args] for a in adds), sorted([a.predicate, *a.args] for a in deletes),
            [[r.fluent, *r.args, d] for r, d in deltas]]


def _effect(data: list) -> Effect:
    atoms = lambda rows: frozenset(Atom(a[0], tuple(a[1:])) for a in rows)  # noqa: E731
    return atoms(data[0]), atoms(data[1]), tuple((FluentRef(d[0], tuple(d[1:-1])), d[-1]) for d in data[2])
