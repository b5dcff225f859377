"""Go-Explore's archive for an executor's MDP: the states reached, grouped into cells by what
is new in them, and the choice of a state to return to.

A share of learning episodes start from a state reached before (through the world's reset
options, as the failure state is) and explore from there. Go-Explore picks *cells*, not
states, and its cells say what matters (in Montezuma's Revenge: room, level, keys held).
Ours say what the KB knows is new: a state's facts about the novelty's new entities and
states, the new items it carries (with how many), what it faces when a new state is on it,
and a new state gone from where it was seen; see :func:`kb_agent.agent.novel.new_facts`.
Every other difference (known items crafted on the way, a known entity removed) falls into
the same cell.

A cell is drawn with weight 1/sqrt(its visits), then a state in it the same way; a state
tried from three times or more keeps its weight if it was solved sometimes but not always,
a tenth of it otherwise (a reverse curriculum: intermediate difficulty first). Where the
novelty brought nothing new, there is one cell, and the choice is the states' own.

Why cells, not states: where the goal sits at the end of a long chain through new facts, the
states reached number in the thousands and the few far along the chain are rarely drawn;
a cell per combination of new facts draws them as often as any other. The measurement:
docs/decisions/evidence.md.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np

from kb_agent.agent.novel import new_facts
from kb_agent.kb import Atom, State


@dataclass
class Entry:
    """A state reached: how to reset to it, the goal it was reached under, and its record."""

    start: object  # an mdp.StartState
    goal: object  # an encoding.Goal
    state: State  # the state in the KB's terms
    cell: frozenset
    visits: int = 0
    tries: int = 0
    successes: int = 0

    def weight(self) -> float:
        """Rarely visited states first; among tried ones, those solved sometimes but not always."""
        novelty = 1.0 / np.sqrt(self.visits)
        if self.tries < 3:
            return novelty
        rate = self.successes / self.tries
        return novelty * (1.0 if 0.1 <= rate <= 0.9 else 0.1)


@dataclass
class Archive:
    """States reached in an MDP, by key, grouped into cells of new facts (module docstring)."""

    new: set[str] = field(default_factory=set)  # the novelty's new entities and states
    facing: str = "facing"  # the detector's names for what is faced and what is carried
    inventory: str = "inventory"
    entries: dict[tuple, Entry] = field(default_factory=dict)
    marked: set[Atom] = field(default_factory=set)  # atoms of new states seen so far
    cells: dict[frozenset, list[Entry]] = field(default_factory=lambda: defaultdict(list))

    def __len__(self) -> int:
        return len(self.entries)

    def remember(self, key: tuple, start, goal, state: State) -> None:
        """One more visit of the state ``key`` (reset by ``start``; ``state`` in the KB's terms)."""
        entry = self.entries.get(key)
        if entry is None:
            seen = {atom for atom in state.atoms if atom.predicate in self.new}
            if seen - self.marked:  # a new state seen somewhere new: "gone from there" is a fact now
                self.marked |= seen
                self._regroup()
            entry = self.entries[key] = Entry(start, goal, state, self.cell(state))
            self.cells[entry.cell].append(entry)
        entry.visits += 1

    def cell(self, state: State) -> frozenset:
        return new_facts(state, self.new, self.marked, self.facing, self.inventory) if self.new else frozenset()

    def _regroup(self) -> None:
        """Cells again after ``marked`` grew (the entries keep the states they were reached in)."""
        self.cells.clear()
        for entry in self.entries.values():
            entry.cell = self.cell(entry.state)
            self.cells[entry.cell].append(entry)

    def visits(self, cell: frozenset) -> int:
        """The visits of a cell: those of its states."""
        return sum(entry.visits for entry in self.cells.get(cell, ()))

    def draw(self, rng: np.random.Generator) -> Entry:
        """A state to return to: a cell by 1/sqrt(its visits), then a state in it by its weight."""
        cells = list(self.cells)
        weights = np.array([1.0 / np.sqrt(self.visits(c)) for c in cells])
        entries = self.cells[cells[int(rng.choice(len(cells), p=weights / weights.sum()))]]
        weights = np.array([e.weight() for e in entries])
        return entries[int(rng.choice(len(entries), p=weights / weights.sum()))]


__all__ = ["Archive", "Entry"]
