"""Luck: when a run of misses of a chance action is too long to be luck."""

from __future__ import annotations

from kb_agent.agent.luck import Luck


def misses_to_a_gap(hits: int, tries: int) -> int:
    luck = Luck()
    luck.start("novelty")
    for k in range(tries):
        luck.count("trade", k < hits)
    misses = 0
    while True:
        luck.count("trade", False)
        misses += 1
        if luck.ran_out("trade", misses):
            return misses


def test_a_run_of_misses_is_a_gap_once_the_actions_own_rate_makes_it_unlikely():
    assert misses_to_a_gap(0, 0) == 7  # nothing known: an even rate
    assert misses_to_a_gap(50, 100) == 7
    assert misses_to_a_gap(20, 100) == 20  # a trader that stays put a step in five (21 / 102)
    assert misses_to_a_gap(98, 98) == 2  # an action that always worked: one retry
    assert misses_to_a_gap(2, 100) > 100


def test_the_counts_begin_again_in_a_new_novelty_only():
    luck = Luck()
    luck.start("a")
    luck.count("trade", True)
    luck.start("a")
    assert luck.tries["trade"] == 1
    luck.start("b")
    assert luck.tries["trade"] == 0 and luck.rate("trade") == 0.5


def test_a_run_of_misses_found_to_be_a_block_leaves_the_count():
    """Two rooms: every state behind the door is a block. Counted as luck, each block would
    lower the rate, and the next state would take longer to be found blocked (2, 4, 6 misses here)."""
    luck = Luck()
    luck.start("two_rooms")
    for _ in range(8):
        luck.count("approach crafting_table", True)
    runs = []
    for _ in range(3):
        misses = 0
        while not luck.ran_out("approach crafting_table", misses):
            luck.count("approach crafting_table", False)
            misses += 1
        luck.blocked("approach crafting_table", misses)
        runs.append(misses)
    assert runs == [2, 2, 2] and luck.rate("approach crafting_table") == 0.9
    luck.blocked("approach crafting_table", 5)  # never below the hits
    assert luck.tries["approach crafting_table"] == luck.hits["approach crafting_table"] == 8
