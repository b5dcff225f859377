"""Luck: how often each env action did what its step said in this novelty, and when a run of
misses is too long to be luck.

An action seen both to work and to miss from one KB state (the transition log's ``chance``)
may be unlucky, or blocked by what the KB's facts cannot say: a target behind the wall of a
second room misses every time from a state in which, on another map, it worked. The agent
counts, per novelty and env action, the single-action steps that did what their operator
said and those that did not. A run of misses is luck while the action's own rate before the
run makes it likelier than ``SIGNIFICANCE``: at an even rate 7 misses in a row are a gap, at
one in five (a trader that stays put a step in five) 21, at nine in ten 2. Learning off, a
chance step is tried again as long as the episode's plans last (FF-Replan).
"""

from __future__ import annotations

from collections import Counter

SIGNIFICANCE = 0.01  # a run of misses less likely than this under the action's rate is a gap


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
        return (1.0 - self.rate(action, misses)) ** misses < SIGNIFICANCE

    def blocked(self, action: str, misses: int) -> None:
        """The last ``misses`` misses were a block, not luck: they leave the count. Else every
        state found blocked lowers the rate, and the next one takes longer to find (two
        rooms: 3 misses, then 7, then 15, from one state after another behind the door)."""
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

