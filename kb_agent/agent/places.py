"""Places: where an action that acts on the spot works, read from the LiDAR round the agent.

The KB's state says what is faced, held and carried, not where the agent stands. An action
seen both to work and to do nothing from one KB state (the transition log's ``chance``) may
hang on the cells round the agent: a thing put down only where there is room round it works
in one place and does nothing in another, with the same facts. :class:`Places` keeps, per
env action, the cells round the agent at each step of it that worked, with the era (an
action that worked and missed taken twice in a row from one place and KB state is chance in
that era, not place): the nearest
two cells of every LiDAR beam, which the beams show exactly (a cell is of the type whose
reading is its distance; where none is, it is of the type before it). :func:`seek` walks
from where such an action did nothing to a place and heading whose cells agree with its
successes where its misses did not, and tries it there.

Which cells matter is a cover of the misses (the version space's most general side): each
miss must disagree with the successes' common value on a chosen cell, the cells that rule
out most misses first, the nearest to the faced cell on a tie. A place is tried when it
agrees on the chosen cells and faces what the KB's state said was faced; a miss there joins
the misses and the cover grows. The walk turns first (a turn's cells are the same cells,
rotated, so no step is spent to read them), then steps to the nearest cell not yet stood on
that may be free (of a type ``forward`` entered, or of one it was not yet tried on), by dead
reckoning, until none is left or the episode ends.

Moves are not sought: the env's ``forward`` and turns are how the walk goes, and its
``approach`` goes from anywhere the target can be reached, so where it starts says nothing
(see the world's module docstring for both contracts).
"""

from __future__ import annotations

import json
import math
from collections import deque
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

import numpy as np

from kb_agent.errors import SourceError
from kb_agent.files import read_json, write_text

if TYPE_CHECKING:
    from kb_agent.agent.session import Session

BEAMS = 8
REACH = 2  # cells per beam: the two nearest are exact in the readings (see the module docstring)
MOVES = ("forward", "left", "right")
TURNS = {0: (), 1: ("right",), 2: ("right", "right"), 3: ("left",)}  # quarter turns clockwise
# the eight beam directions clockwise from the heading, as (right, ahead) steps in the agent's frame
_FRAME = ((0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1), (-1, 0), (-1, 1))
_DISTANCES = np.arange(1, REACH + 1)
Local = tuple  # (str | None, ...): BEAMS * REACH cell types, beam by beam, nearest first


def local(obs: dict[str, Any], info: dict[str, Any]) -> Local:
    """The cells round the agent, from the LiDAR readings of ``obs`` (see the module
    docstring); None where a beam leaves the map at once (one that leaves it after one cell
    reads that cell's type again)."""
    names = info["entity_names"]
    # per beam and distance, whether some type reads it, and the first that does (one array
    # pass: this runs on every step of a session and of RL training)
    hits = np.asarray(obs["lidar"])[:, :, None] == _DISTANCES
    seen, first = hits.any(axis=1), hits.argmax(axis=1)
    cells: list[str | None] = []
    for beam in range(len(seen)):
        last = None
        for d in range(REACH):
            last = names[first[beam, d]] if seen[beam, d] else (last if d else None)
            cells.append(last)
    return tuple(cells)


def rotated(cells: Local, quarters: int) -> Local:
    """The cells as seen after ``quarters`` quarter turns clockwise."""
    shift = (2 * quarters % BEAMS) * REACH
    return cells[shift:] + cells[:shift]


def _offset(index: int) -> tuple[int, int]:
    right, ahead = _FRAME[index // REACH]
    distance = index % REACH + 1
    return right * distance, ahead * distance


def _nearness(index: int) -> float:
    """How far the cell is from the faced one (one ahead), for ties."""
    right, ahead = _offset(index)
    return math.hypot(right, ahead - 1)


class Places:
    """Per env action, the cells round the agent where it worked, with the era (the newest
    ``cap`` of each action), and the (action, era) pairs seen to work and miss in one place
    (``random``)."""

    def __init__(self, cap: int = 50):
        self.cap = cap
        self.worked: dict[str, list[tuple[int, Local]]] = {}  # action -> [(era, cells)], oldest first
        self.random: set[tuple[str, int]] = set()

    def add(self, action: str, era: int, cells: Local) -> None:
        rows = self.worked.setdefault(action, [])
        rows.append((era, cells))
        del rows[:-self.cap]

    def again(self, step: tuple, last: tuple | None, era: int) -> None:
        """``step`` (action, cells, KB state before it, worked) came right after ``last`` (the
        step before, alike): one action taken twice in a row in one place and KB state with
        two outcomes is chance there in ``era``, and where it is done does not decide it
        (walking elsewhere is no remedy)."""
        if last is not None and last[:3] == step[:3] and last[3] != step[3]:
            self.random.add((step[0], era))

    def successes(self, action: str, era: int) -> list[Local]:
        """Where ``action`` worked in ``era``; where it has not worked there yet, where it
        worked before (the places it was done in then, not yet told from where it misses now)."""
        rows = self.worked.get(action, ())
        return [cells for e, cells in rows if e == era] or [cells for _, cells in rows]

    def passable(self) -> set[str]:
        """The cell types the agent was seen to step into (what ``forward`` faced when it worked)."""
        return {cells[0] for _, cells in self.worked.get("forward", ()) if cells[0] is not None}

    def cover(self, action: str, era: int, misses: Iterable[Local]) -> dict[int, str] | None:
        """The cells that tell this era's successes of ``action`` from ``misses`` (see the
        module docstring), with the type each must be; None when it never worked. Where
        some miss agrees with the successes wherever they agree, what decided is out of the
        beams' sight: then every cell they agree on is asked for (the most specific bound)."""
        worked = self.successes(action, era)
        if not worked:
            return None
        common = {i: worked[0][i] for i in range(len(worked[0]))
                  if worked[0][i] is not None and all(cells[i] == worked[0][i] for cells in worked)}
        left = list(misses)
        chosen: dict[int, str] = {}
        while left:
            ruling = {i: sum(m[i] != t for m in left) for i, t in common.items() if i not in chosen}
            best = max(ruling, key=lambda i: (ruling[i], -_nearness(i), -i), default=None)
            if best is None or ruling[best] == 0:
                return common
            chosen[best] = common[best]
            left = [m for m in left if m[best] == common[best]]
        return chosen

    # --- on disk, beside the transition log ----------------------------------------

    def save(self, path: Path) -> None:
        data = {"cap": self.cap, "worked": {a: [[e, list(c)] for e, c in rows] for a, rows in self.worked.items()},
                "random": sorted([a, e] for a, e in self.random)}
        write_text(path, json.dumps(data))

    @classmethod
    def load(cls, path: Path) -> Places:
        places = cls()
        if not path.is_file():
            return places
        data = read_json(path)
        try:
            places.cap = int(data["cap"])
            places.worked = {a: [(int(e), tuple(c)) for e, c in rows] for a, rows in data["worked"].items()}
            places.random = {(str(a), int(e)) for a, e in data["random"]}
            if any(len(c) != BEAMS * REACH for rows in places.worked.values() for _, c in rows):
                raise ValueError(f"a row of cells is not {BEAMS * REACH} long")
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise SourceError(f"not a places file kb-agent wrote ({type(exc).__name__}: {exc})", file=str(path)) from None
        return places


def seekable(action: str) -> bool:
    """Whether where the agent stands may decide ``action``: not a move (see the module
    docstring), nor a ``select``, which the inventory decides."""
    return action not in MOVES and not action.startswith(("approach ", "select "))


class _Walk:
    """Where the agent is relative to where the seek began, and the cells it saw on the way."""

    def __init__(self) -> None:
        self.at, self.heading = (0, 0), 0  # heading in quarter turns clockwise from the start
        self.seen: dict[tuple[int, int], str | None] = {}
        self.stood: set[tuple[int, int]] = {(0, 0)}
        self.shut: set[tuple[int, int]] = set()  # cells a step into did nothing

    def cell(self, index: int) -> tuple[int, int]:
        right, ahead = _offset(index)
        for _ in range(self.heading):  # one quarter turn clockwise: its ahead is the start's right
            right, ahead = ahead, -right
        return self.at[0] + right, self.at[1] + ahead

    def see(self, cells: Local) -> None:
        for i, kind in enumerate(cells):
            self.seen.setdefault(self.cell(i), kind)
            if kind is not None:
                self.seen[self.cell(i)] = kind

    def route(self, passable: set[str], refused: set[str]) -> list[tuple[int, int]] | None:
        """The cells to the nearest seen cell not stood on that may be free, by such cells: of
        a type stepped into (``passable``), or of one not yet tried (not ``refused``)."""
        free = {c for c, kind in self.seen.items() if kind is not None and c not in self.shut
                and (kind in passable or kind not in refused)} | self.stood
        back, queue = {self.at: None}, deque([self.at])
        while queue:
            cell = queue.popleft()
            if cell not in self.stood:
                path = []
                while cell != self.at:
                    path.append(cell)
                    cell = back[cell]
                return path[::-1]
            for dx, dy in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                nxt = (cell[0] + dx, cell[1] + dy)
                if nxt in free and nxt not in back:
                    back[nxt] = cell
                    queue.append(nxt)
        return None

    def quarters_to(self, cell: tuple[int, int]) -> int:
        """Quarter turns clockwise from the heading to face the neighbouring ``cell``."""
        step = (cell[0] - self.at[0], cell[1] - self.at[1])
        heading = {(0, 1): 0, (1, 0): 1, (0, -1): 2, (-1, 0): 3}[step]
        return (heading - self.heading) % 4


def seek(session: Session, action: str, places: Places, era: int) -> bool:
    """After ``action`` did nothing where the agent stands, walk to a place where its
    successes' cells say it works and try it there, until it works (True) or no place is
    left to try or the episode ends (False). The faced type is kept: the KB's state held
    the operator's precondition with it. An action seen to work and miss in one place
    (:meth:`Places.again`) is left where it is."""
    if (action, era) in places.random:
        return False
    faced = session.info["facing"]
    misses = [local(session.obs, session.info)]
    walk, tried, passable, refused = _Walk(), set(), places.passable(), set()
    while not session.done:
        here = local(session.obs, session.info)
        walk.see(here)
        cells = places.cover(action, era, misses)
        if cells is None:
            return False
        quarters = next((q for q in (0, 1, 3, 2) if (walk.at, (walk.heading + q) % 4) not in tried
                         and rotated(here, q)[0] == faced
                         and all(rotated(here, q)[i] == kind for i, kind in cells.items())), None)
        if quarters is not None:
            if not _turn(session, walk, quarters):
                return False
            tried.add((walk.at, walk.heading))
            if not session.step(action):
                return False
            if session.info["action_effect"]:
                return True
            misses.append(local(session.obs, session.info))
            continue
        route = walk.route(passable, refused)
        if not route or not _turn(session, walk, walk.quarters_to(route[0])):
            return False
        kind = walk.seen[route[0]]
        if not session.step("forward") or session.done:
            return False
        if session.info["action_effect"]:
            walk.at = route[0]
            walk.stood.add(walk.at)
            passable.add(kind)
        else:  # not free after all
            walk.shut.add(route[0])
            if kind not in passable:
                refused.add(kind)
    return False


def _turn(session: Session, walk: _Walk, quarters: int) -> bool:
    for move in TURNS[quarters]:
        if session.done or not session.step(move):
            return False
        walk.heading = (walk.heading + (1 if move == "right" else -1)) % 4
    return not session.done


def face(session: Session, kind: str) -> bool:
    """Face a cell of ``kind`` beside the agent by turning, where the world's ``approach``
    does not serve that type (it serves every type but free space and the map's border);
    True once it is faced. Nothing is done where no cell beside the agent is of it."""
    if session.info["facing"] == kind:
        return True
    if kind not in session.info["entity_names"]:
        return False
    here = local(session.obs, session.info)
    quarters = next((q for q in (1, 3, 2) if rotated(here, q)[0] == kind), None)
    return quarters is not None and _turn(session, _Walk(), quarters) and session.info["facing"] == kind

