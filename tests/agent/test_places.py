"""Places: the cells round the agent read from the LiDAR, and the seek for a place an action
that hangs on them works in."""

from __future__ import annotations

import json

import numpy as np
import pytest

from kb_agent.agent import Agent
from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.executors import ScriptedExecutor
from kb_agent.agent.session import Session
from kb_agent.agent.places import REACH, Places, _Walk, local, rotated, seekable
from kb_agent.agent.ways import clear, clearers
from kb_agent.errors import SourceError
from kb_agent.world import make_env

NAMES = ["air", "wall", "tree"]


def scan(**beams) -> dict:
    """A LiDAR reading: ``b0=[(type, distance), ...]``, beams not named see nothing."""
    lidar = np.zeros((8, len(NAMES)), dtype=np.float32)
    for beam, hits in beams.items():
        for kind, distance in hits:
            lidar[int(beam[1:]), NAMES.index(kind)] = distance
    return {"lidar": lidar}


def test_the_two_nearest_cells_of_a_beam_are_read_exactly_from_its_readings():
    obs = scan(b0=[("air", 1), ("tree", 2)], b2=[("air", 1), ("wall", 3)], b4=[("wall", 1)])
    cells = local(obs, {"entity_names": NAMES})
    assert cells[0 * REACH: 1 * REACH] == ("air", "tree")
    assert cells[2 * REACH: 3 * REACH] == ("air", "air")  # no reading at 2: the type before it again
    assert cells[4 * REACH: 5 * REACH] == ("wall", "wall")
    assert cells[6 * REACH: 7 * REACH] == (None, None)  # the beam leaves the map


def test_a_turn_rotates_the_cells_it_sees():
    cells = local(scan(b2=[("tree", 1)]), {"entity_names": NAMES})
    assert rotated(cells, 1)[0] == "tree"  # what was on the right is ahead after a right turn
    assert rotated(cells, 3)[4 * REACH] == "tree"  # and behind after a left turn
    assert rotated(cells, 4) == cells


def test_dead_reckoning_turns_the_agents_frame_into_the_start_frame():
    walk = _Walk()
    assert walk.cell(0) == (0, 1)  # one ahead
    walk.heading = 1  # turned right: its ahead is the start's right
    assert walk.cell(0) == (1, 0) and walk.cell(2 * REACH) == (0, -1)
    walk.heading = 2
    assert walk.cell(0) == (0, -1)
    assert walk.quarters_to((1, 0)) == 3  # facing back, the start's right is a left turn away


def cells(**kinds) -> tuple:
    """16 cells, all air but those named ``c<index>=type``."""
    out = ["air"] * (8 * REACH)
    for key, kind in kinds.items():
        out[int(key[1:])] = kind
    return tuple(out)


def test_the_cover_asks_only_for_cells_that_tell_a_success_from_a_miss():
    places = Places()
    places.add("build", 0, cells(c8="wall"))
    places.add("build", 0, cells(c8="tree"))  # behind: the successes disagree, so it never matters
    cover = places.cover("build", 0, [cells(c1="tree", c8="wall")])
    assert cover == {1: "air"}  # two ahead must be free, nothing else asked
    # two misses, each told apart by a cell of its own: both cells asked for
    assert places.cover("build", 0, [cells(c1="tree"), cells(c3="wall")]) == {1: "air", 3: "air"}
    assert places.cover("never", 0, [cells()]) is None
    # in an era where it has not worked yet, where it worked before is where to look
    assert places.cover("build", 1, [cells(c1="tree")]) == {1: "air"}
    places.add("build", 1, cells(c1="tree"))
    assert places.cover("build", 1, [cells(c1="tree", c2="wall")]) == {2: "air"}  # its own successes only


def test_a_miss_the_cells_cannot_tell_asks_for_every_cell_the_successes_agree_on():
    places = Places()
    places.add("build", 0, cells(c8="wall"))
    places.add("build", 0, cells(c8="tree"))
    cover = places.cover("build", 0, [cells(c8="wall")])
    assert 8 not in cover and len(cover) == 8 * REACH - 1


def test_an_action_that_worked_and_missed_twice_in_a_row_in_one_place_is_chance_there():
    places = Places()
    here, there = cells(), cells(c1="tree")
    places.again(("trade", here, "s", True), ("trade", there, "s", False), 0)  # another place: no evidence
    places.again(("trade", here, "s", True), ("select stick", here, "s", False), 0)  # another action between
    places.again(("trade", here, "s", True), ("trade", here, "t", False), 0)  # another KB state (used up)
    assert not places.random
    places.again(("trade", here, "s", True), ("trade", here, "s", False), 0)
    assert places.random == {("trade", 0)}  # in that era only


def test_moves_are_not_sought():
    assert not seekable("forward") and not seekable("left") and not seekable("approach tree")
    assert not seekable("select stick")
    assert seekable("place_sapling")


def test_places_are_saved_and_a_bad_file_is_named(tmp_path):
    places = Places(cap=3)
    for k in range(5):
        places.add("build", 0, cells(c0="tree" if k else "air"))
    assert len(places.worked["build"]) == 3  # the newest only
    places.random.add(("trade", 2))
    places.save(tmp_path / "places.json")
    again = Places.load(tmp_path / "places.json")
    assert again.worked == places.worked and again.cap == 3 and again.random == {("trade", 2)}
    (tmp_path / "bad.json").write_text(json.dumps({"cap": 3, "worked": {"build": [[0]]}, "random": []}))
    with pytest.raises(SourceError, match="bad.json.*not a places file"):
        Places.load(tmp_path / "bad.json")
    assert Places.load(tmp_path / "absent.json").worked == {}


def test_an_action_refused_for_want_of_room_is_done_where_there_is_room():
    """A real world where a station is put down only with room all round it: where the
    first try does nothing, the executor walks to a place whose cells agree with where it
    worked before, and it works there. No rule of the world is read: only the LiDAR."""
    agent = Agent.from_domain("pogostick")
    env = make_env("pogostick", ["build_table"])
    places, log = Places(), TransitionLog()
    executor = ScriptedExecutor(agent.kb, "break", ("build_table",))  # any operator: the template is run

    def session(seed: int) -> Session:
        s = Session(env, agent.detector, log=log, places=places)
        s.reset(seed=seed, options={"inventory": {"plank": 40}})
        return s

    worked = missed = 0
    for seed in range(12):  # where it works is learned from the steps that worked
        s = session(seed)
        for action in ("forward", "left", "forward", "right", "right", "forward", "build_table"):
            s.step(action)
        worked += s.info["action_effect"] and s.transitions[-1].action == "build_table"
    assert worked and places.successes("build_table", log.era)
    log.chance.add("build_table")  # as the log marks it once it works and misses from one KB state
    for seed in range(12, 40):
        s = session(seed)
        if s.info["facing"] != "air":
            continue
        s.step("build_table")
        if s.info["action_effect"]:
            continue
        missed += 1
        outcome = executor.run(s, ())
        assert outcome.completed and s.info["facing"] == "crafting_table", seed
        assert s.info["inventory"]["plank"] == 36 and outcome.steps > 1
    assert missed >= 3
    for seed in range(40, 80):  # an action never seen to vary from one KB state is not seeked
        s = Session(env, agent.detector, log=TransitionLog(), places=places)
        s.reset(seed=seed, options={"inventory": {"plank": 40}})
        outcome = executor.run(s, ())
        if not s.transitions[-1].effect:
            assert outcome.steps == 1 and s.info["facing"] == "air"
            break
    else:
        pytest.fail("build_table worked at every start")


def explore(session: Session) -> None:
    for action in ("forward", "left", "forward", "right", "right", "forward"):
        session.step(action)


@pytest.mark.parametrize("novelty, removed, held", [("fence", "fence", None), ("thorny_table", "thorns", "stick")])
def test_an_approach_walled_off_clears_its_way_with_what_was_seen_to_remove_a_thing(novelty, removed, held):
    """A real world where what the agent must reach is walled in by things one action removes
    (with a stick selected, for thorns): once the log saw that action remove one and nothing
    else, an approach that finds no path clears one and approaches again."""
    agent = Agent.from_domain("pogostick")
    env = make_env("pogostick", [novelty])
    places, log = Places(), TransitionLog()
    target = {"fence": "tree", "thorny_table": "crafting_table"}[novelty]

    def session(seed: int) -> Session:
        s = Session(env, agent.detector, log=log, places=places)
        s.reset(seed=seed, options={"inventory": {"stick": 2}})
        agent.adopt_unknowns(s.info, actions=True)  # the KB names the new thing, as recovery does
        log.follow(agent.kb)
        return s

    s = session(0)
    for action in ("approach " + removed, "break", "select stick", "break", "approach tree", "break"):
        s.step(action)
    assert clearers(log, agent.detector.names) == [(removed, "break", held, "air")]  # not the tree: it gives a log
    assert "forward" not in places.worked  # where the cell it leaves can be entered is not known yet
    walled = 0
    for seed in range(1, 12):
        s = session(seed)
        s.step("approach " + target)
        if s.info["action_effect"]:
            continue
        walled += 1
        assert s.info["reason"] == "no path"
        assert clear(s, "approach " + target, places.passable()) and s.info["facing"] == target
        assert s.info["world"][removed] < env.reset(seed=seed)[1]["world"][removed]
    assert walled >= 3 and "air" in places.passable()  # the first way it cleared, it stepped into
    # that step faced what lay beyond the cleared cell: the map's doing, not evidence of `forward`
    assert log.seen["forward"] == 0


def test_an_approach_the_world_does_not_serve_turns_to_face_free_space_beside_the_agent():
    """The world's `approach` serves every type but free space: a KB that plans to face free
    space (to plant there) has it faced by turning, where a free cell is beside the agent."""
    agent = Agent.from_domain("trading")
    env = make_env("trading")
    approach = agent.store.get("approach")
    turned = 0
    for seed in range(20):
        s = Session(env, agent.detector, places=Places())  # the methods with action models keep places
        s.reset(seed=seed)
        s.step("approach tree")
        assert s.info["facing"] == "tree" and "approach air" not in s.info["action_names"]
        outcome = approach.run(s, ("tree", "air"))
        if outcome.completed:
            turned += 1
            assert s.info["facing"] == "air" and 1 <= outcome.steps <= 2
        else:
            assert "no action 'approach air'" in outcome.message and s.info["facing"] == "tree"
    assert turned >= 15
    s = Session(env, agent.detector)  # without places (the paper's baselines): the world's action or nothing
    s.reset(seed=0)
    s.step("approach tree")
    assert not approach.run(s, ("tree", "air")).completed and s.info["facing"] == "tree"


def test_a_repair_that_finds_no_place_leaves_the_miss_judged_where_it_missed():
    """The walk of a seek that finds nothing leaves the agent elsewhere, facing something
    else; the step is still the miss it was (a refusal where the KB's precondition held),
    not an effect gone missing."""
    agent = Agent.from_domain("pogostick")
    env = make_env("pogostick", ["build_table"])
    places, log = Places(), TransitionLog()
    places.add("build_table", log.era, tuple(["tree"] * (8 * REACH)))  # a place no map has
    log.chance.add("build_table")
    executor = ScriptedExecutor(agent.kb, "break", ("build_table",))
    for seed in range(40):
        s = Session(env, agent.detector, log=log, places=places)
        s.reset(seed=seed, options={"inventory": {"plank": 40}})
        if s.info["facing"] != "air":
            continue
        outcome = executor.run(s, ())
        if s.transitions[0].effect:
            continue
        assert outcome.missed is not None and outcome.steps > 1  # it walked
        assert outcome.missed[0] == s.transitions[0].after and outcome.missed[1] == "no rule applies"
        assert outcome.judged(s.state) == s.transitions[0].after and len(s.transitions) > 1  # it walked on
        break
    else:
        pytest.fail("build_table worked at every start")


def test_an_action_that_worked_from_the_same_facts_on_another_map_is_sought_too():
    """The maps' counts differ, so no KB state was seen to give two outcomes; but the action
    worked in this novelty from the same facts but the counts: on this map, what differs is
    where the agent stands."""
    from kb_agent.agent.session import worked_alike
    from kb_agent.kb import FluentRef

    agent = Agent.from_domain("pogostick")
    env = make_env("pogostick", ["build_table"])
    log = TransitionLog()
    log.start_era("build_table")
    s = Session(env, agent.detector, log=log)
    s.reset(seed=1, options={"inventory": {"plank": 40}})
    s.step("build_table")
    assert s.transitions[-1].effect
    worked = s.transitions[-1].before
    air = FluentRef("world", ("air",))
    other_map = worked.with_changes(frozenset(), frozenset(), {air: worked.values[air] + 3})
    assert worked_alike(log, "build_table", other_map, "world")
    fewer = worked.with_changes(frozenset(), frozenset(), {FluentRef("inventory", ("plank",)): 3})
    assert not worked_alike(log, "build_table", fewer, "world")  # carried otherwise: the facts differ
    log.start_era("next")
    assert not worked_alike(log, "build_table", other_map, "world")  # another novelty's success
