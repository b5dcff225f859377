"""The executors' Go-Explore archive: cells of new facts, and which state it returns to."""

from __future__ import annotations

from collections import Counter

import numpy as np

from kb_agent.agent.archive import Archive
from kb_agent.kb import Atom, FluentRef, State

FIRE = Atom("on_fire", ("crafting_table",))
FACING_TABLE = Atom("facing", ("crafting_table",))


def state(*atoms: Atom, **carried: int) -> State:
    return State(frozenset(atoms), {FluentRef("inventory", (item,)): n for item, n in carried.items()})


def remember(archive: Archive, s: State, times: int = 1) -> None:
    key = (s.atoms, tuple(sorted((ref.args, n) for ref, n in s.values.items())))
    for _ in range(times):
        archive.remember(key, start=key, goal=None, state=s)


def test_states_that_differ_only_in_old_things_share_a_cell():
    archive = Archive(new={"water", "bowl", "on_fire"})
    remember(archive, state(plank=4, stick=7))
    remember(archive, state(plank=2, stick=9))  # crafted on the way: the same cell
    remember(archive, state(plank=4, water=1))
    remember(archive, state(plank=4, water=2))  # one more unit of a new item: another cell
    assert len(archive) == 4
    assert sorted(len(entries) for entries in archive.cells.values()) == [1, 1, 2]


def test_a_rare_cell_is_drawn_far_more_often_than_its_share_of_states():
    archive = Archive(new={"water"})
    for n in range(50):  # fifty states that are all alike in what is new
        remember(archive, state(plank=n))
    remember(archive, state(water=5))
    rng = np.random.default_rng(0)
    drawn = Counter(dict(archive.draw(rng).state.values).get(FluentRef("inventory", ("water",)), 0)
                    for _ in range(1000))
    # a cell by 1/sqrt(its visits): 1 / (1 + 1/sqrt(50)) = 0.88 of draws; one state of 51 before
    assert 800 < drawn[5] < 950


def test_a_new_state_gone_from_where_it_was_seen_is_a_fact_of_its_own():
    archive = Archive(new={"on_fire", "water"})
    before = state(FACING_TABLE, stick=7)
    remember(archive, before, times=5)
    remember(archive, state(FIRE, FACING_TABLE, stick=7, water=5))
    out = state(FACING_TABLE, stick=7, iron=4)  # the fire put out
    remember(archive, out)
    # once the fire was seen, the states without it lack it, the first one too (regrouped);
    # what is faced counts where a new state was on it
    lacks = frozenset({("lacks", "on_fire", "crafting_table"), ("facing", "crafting_table")})
    burning = frozenset({("on_fire", "crafting_table"), ("facing", "crafting_table"), ("carries", "water", 5)})
    assert set(archive.cells) == {lacks, burning}
    assert archive.visits(lacks) == 6  # before x 5, and out


def test_without_new_things_there_is_one_cell_and_rarely_visited_states_come_first():
    archive = Archive()
    remember(archive, state(plank=1), times=100)
    remember(archive, state(plank=2))
    assert list(archive.cells) == [frozenset()]
    rng = np.random.default_rng(1)
    rare = sum(archive.draw(rng).state == state(plank=2) for _ in range(500))
    assert rare > 400  # weights 1 against 1/sqrt(100): 0.91 of draws


def test_states_solved_always_or_never_are_returned_to_less():
    archive = Archive()
    remember(archive, state(plank=1))
    remember(archive, state(plank=2))
    solved, open_ = (archive.entries[k] for k in list(archive.entries))
    solved.tries, solved.successes = 10, 10
    open_.tries, open_.successes = 10, 5
    rng = np.random.default_rng(2)
    assert sum(archive.draw(rng) is open_ for _ in range(500)) > 400  # 1 against 0.1
