"""Action models from transitions: effects grouped, rules by sequential covering, the log."""

from __future__ import annotations

import itertools

from kb_agent.agent.action_models import TransitionLog, effect_of, learn_rules, operator_base
from kb_agent.agent.action_models.covering import Condition
from kb_agent.agent.action_models.rules import suspicions
from kb_agent.kb import Atom, FluentRef, OperatorMeta, Provenance, State, holds

WATER, BOWL = FluentRef("inventory", ("water",)), FluentRef("inventory", ("bowl",))
FACING_TAP = Atom("facing", ("water_tap",))


def tap_world(water: int, bowl: int, facing_tap: bool) -> State:
    """The fire novelty's tap: +1 water when facing it, up to 5 with a bowl, else up to 1."""
    return State(frozenset({FACING_TAP} if facing_tap else {Atom("facing", ("air",))}), {WATER: water, BOWL: bowl})


def tap_step(state: State) -> State:
    water, bowl = state.values[WATER], state.values[BOWL]
    if FACING_TAP in state.atoms and water < (5 if bowl else 1):
        return State(state.atoms, {WATER: water + 1, BOWL: bowl})
    return state


def tap_log() -> TransitionLog:
    log = TransitionLog()
    for water, bowl, facing in itertools.product(range(6), (0, 1), (True, False)):
        before = tap_world(water, bowl, facing)
        log.add("collect_water", before, tap_step(before))
    return log


def test_effects_are_grouped_by_what_changed():
    before = tap_world(0, 1, True)
    adds, deletes, deltas = effect_of(before, tap_step(before))
    assert not adds and not deletes and deltas == ((WATER, 1),)
    assert effect_of(before, before) is None


def test_rules_predict_the_tap_exactly_on_every_state():
    rules = learn_rules(tap_log(), min_support=1)
    assert {r.action for r in rules} == {"collect_water"}
    ops = [r.operator(f"{operator_base(r.action)}_{i + 1}", Provenance("observed", "test")) for i, r in enumerate(rules)]
    for water, bowl, facing in itertools.product(range(6), (0, 1), (True, False)):
        state = tap_world(water, bowl, facing)
        changes = tap_step(state) != state
        applicable = [op for op in ops if holds(op.precondition, state)]
        assert bool(applicable) == changes, (state, [str(op.precondition) for op in ops])
        for op in applicable:
            assert op.apply((), state) == tap_step(state)


def test_a_rule_needs_the_count_it_spends_and_is_named_after_its_action():
    log = TransitionLog()
    for water in range(8):
        before = State(frozenset({Atom("facing", ("crafting_table",)), Atom("on_fire", ("crafting_table",))}),
                       {WATER: water})
        after = State(frozenset({Atom("facing", ("crafting_table",))}), {WATER: water - 5}) if water >= 5 else before
        log.add("extinguish", before, after)
    [rule] = learn_rules(log)
    op = rule.operator(f"{operator_base('extinguish')}_1", Provenance("observed", "fire"))
    assert op.name == "observed_extinguish_1" and op.meta == OperatorMeta(action="extinguish", support=3)
    assert "(>= (inventory water) 5)" in str(op.precondition)
    assert "(not (on_fire crafting_table))" in " ".join(map(str, op.effects))


def test_an_action_whose_outcome_is_not_a_function_of_the_state_gets_no_rule():
    log = TransitionLog()
    here = State(frozenset({Atom("facing", ("air",))}), {WATER: 0})
    for k in range(40):  # `forward` lands on whatever the map holds
        log.add("forward", here, State(frozenset({Atom("facing", ("tree" if k % 2 else "wall",))}), {WATER: 0}))
    assert not log.deterministic("forward")
    assert learn_rules(log, min_support=1) == []


def test_what_the_kb_already_predicts_makes_no_rule():
    assert learn_rules(tap_log(), explained=lambda action, before, after: True) == []


def test_the_newest_outcome_from_a_state_wins():
    log = TransitionLog()
    before = tap_world(0, 0, True)
    log.add("collect_water", before, tap_step(before))
    log.add("collect_water", before, before)  # the world changed: the tap is dry now
    assert before not in log.effective["collect_water"] and before in log.ineffective["collect_water"]
    assert log.conflicts["collect_water"] == 1


def test_the_log_round_trips_through_disk(tmp_path):
    log = tap_log()
    log.save(tmp_path / "t.json.gz")
    back = TransitionLog.load(tmp_path / "t.json.gz")
    assert back.effective == log.effective and back.ineffective == log.ineffective
    assert back.classes(1) == log.classes(1) == 1
    assert [str(r) for r in learn_rules(back, min_support=1)] == [str(r) for r in learn_rules(log, min_support=1)]
    assert back.peak == log.peak and log.peak  # the most of each fluent seen, read back from the states


def test_the_most_seen_survives_the_cap_and_the_disk(tmp_path):
    """A state the cap let go still counts for the most seen, after a resume too."""
    log = TransitionLog(cap=1)
    for water in (5, 1, 2):
        before = tap_world(water, 0, True)
        log.add("collect_water", before, tap_step(before))
    log.save(tmp_path / "t.json.gz")
    back = TransitionLog.load(tmp_path / "t.json.gz")
    assert back.peak == log.peak and max(back.peak.values()) >= 5


def test_the_log_knows_the_most_of_each_fluent_seen():
    log = tap_log()
    values = [v for t in (log.effective, log.ineffective) for table in t.values()
              for s in table for v in s.values.items()]
    for ref, _ in values:
        assert log.peak[ref] >= max(v for r, v in values if r == ref)
    assert FluentRef("inventory", ("nothing_seen",)) not in log.peak


def test_a_bad_log_file_is_refused_with_its_name(tmp_path):
    import pytest

    from kb_agent.errors import KBAgentError

    path = tmp_path / "t.json.gz"
    path.write_bytes(b"not gzip")
    with pytest.raises(KBAgentError, match="t.json.gz"):
        TransitionLog.load(path)


def test_an_outcome_only_a_past_era_showed_is_dropped():
    log, log_count, air = TransitionLog(), FluentRef("inventory", ("tree_log",)), FluentRef("world", ("air",))
    log.start_era("initial")
    for n in range(5):
        before = State(frozenset({Atom("facing", ("tree",))}), {log_count: n, air: 93})
        log.add("break", before, State(frozenset({Atom("facing", ("air",))}), {log_count: n + 1, air: 94}))
    # only what the effect itself implies: the deleted atom held
    assert [[str(c) for c in r.conditions] for r in learn_rules(log)] == [["(facing tree)"]]
    log.start_era("axe_to_break")  # an axe now fills a cell, and bare hands fell no tree
    log.add("break", State(frozenset({Atom("facing", ("tree",))}), {log_count: 0, air: 92}),
            State(frozenset({Atom("facing", ("tree",))}), {log_count: 0, air: 92}))
    assert learn_rules(log) == []


def test_a_fact_the_kb_had_no_word_for_is_unknown_not_false():
    """A tap that fails at a burning table, seen before `on_fire` was a predicate: that
    counter-example must not make the era the only explanation of the failure."""
    log, fire = TransitionLog(), Atom("on_fire", ("crafting_table",))
    tap, plank = FluentRef("inventory", ("tree_tap",)), FluentRef("inventory", ("plank",))
    facing = Atom("facing", ("crafting_table",))
    log.set_words({"facing", "crafting_table", "plank", "tree_tap"})
    log.start_era("axe")
    for n in range(4, 8):
        log.add("craft_tree_tap", State(frozenset({facing}), {plank: n, tap: 0}),
                State(frozenset({facing}), {plank: n - 4, tap: 1}))
    log.start_era("fire")
    burning = State(frozenset({facing}), {plank: 6, tap: 0})  # seen before the diagnosis
    log.add("craft_tree_tap", burning, burning)
    log.set_words({"facing", "crafting_table", "plank", "tree_tap", "on_fire"})
    burning = State(frozenset({facing, fire}), {plank: 5, tap: 0})
    log.add("craft_tree_tap", burning, burning)
    [rule] = learn_rules(log)
    assert "(not (on_fire crafting_table))" in map(str, rule.conditions)


def test_a_deleted_atom_is_a_condition_of_its_rule():
    """The blast took the ore the agent faced: every rule for that outcome needs the ore faced,
    even where another fact (an axe held) was what set the one failure apart."""
    log = TransitionLog()
    iron, dynamite = FluentRef("inventory", ("iron",)), FluentRef("inventory", ("dynamite",))
    ore = State(frozenset({Atom("facing", ("iron_ore",))}), {iron: 0, dynamite: 1})
    log.add("blast", ore, State(frozenset({Atom("facing", ("air",))}), {iron: 4, dynamite: 0}))
    held = State(frozenset({Atom("facing", ("tree",)), Atom("holding", ("axe",))}), {iron: 0, dynamite: 1})
    log.add("blast", held, held)
    [rule] = learn_rules(log, min_support=1)
    assert "(facing iron_ore)" in map(str, rule.conditions)
    assert "(>= (inventory dynamite) 1)" in map(str, rule.conditions)


AIR, DOOR = FluentRef("world", ("air",)), FluentRef("world", ("door",))
FACING_AIR, FACING_TABLE = Atom("facing", ("air",)), Atom("facing", ("crafting_table",))


def room(air: int, door: int) -> State:
    return State(frozenset({FACING_AIR}), {AIR: air, DOOR: door})


def approached(state: State) -> State:
    return State(frozenset({FACING_TABLE}), dict(state.values))


def test_a_count_the_action_does_not_change_is_tested_for_presence_only():
    """Two rooms: the table was reached on one map with the door closed (it stood on the
    agent's side), missed on another, and reached there once the door was open. The air
    cells tell all three apart (90 > 81 > 80), but by the maps they were seen on; presence
    is what the door's count can say."""
    log = TransitionLog()
    log.add("approach crafting_table", room(90, 1), approached(room(90, 1)))
    log.add("approach crafting_table", room(80, 1), room(80, 1))
    log.add("approach crafting_table", room(81, 0), approached(room(81, 0)))
    rules = learn_rules(log, min_support=1)
    conditions = {str(c) for r in rules for c in r.conditions}
    assert conditions == {"(facing air)", "(<= (world door) 0)"}, conditions  # (facing air): the effect deletes it


def test_a_chance_action_is_learned_from_where_it_worked_and_where_it_was_blocked(tmp_path):
    log = TransitionLog()
    action = "approach crafting_table"
    log.add(action, room(90, 1), approached(room(90, 1)))
    log.add(action, room(90, 1), room(90, 1))  # two outcomes from one state: chance
    log.add(action, room(81, 0), approached(room(81, 0)))
    assert action in log.chance
    learned = lambda log: {str(c) for r in learn_rules(log, min_support=1, by_chance=[action]) for c in r.conditions}  # noqa: E731
    assert learned(log) == {"(facing air)"}  # from where it worked only: facing air, it works anywhere
    log.block(action, room(80, 1))  # missed there more often than its luck allows
    assert learned(log) == {"(facing air)", "(<= (world door) 0)"}
    log.save(tmp_path / "log.json.gz")
    assert learned(TransitionLog.load(tmp_path / "log.json.gz")) == {"(facing air)", "(<= (world door) 0)"}
    log.add(action, room(80, 1), approached(room(80, 1)))  # it worked from there after all: luck
    assert not log.blocked[action]


def test_a_chance_actions_rule_is_read_from_the_novelty_s_new_thing_first():
    """Two rooms, as the inquiry saw it (seed 3): the table reached on maps where it stood on
    the agent's side with the door shut (sticks carried), blocked behind the door (none
    carried), and reached once the door was broken. Covering alone tells the blocked states
    apart by the sticks; with the door's count a suspect, the rule is the door gone, and the
    maps it worked on with the door shut are luck the KB cannot tell from a block. The
    other approaches take the same suspicion (the tree may be behind the door too), but the
    door's own."""
    stick = FluentRef("inventory", ("stick",))
    carrying = lambda air, door, sticks: State(frozenset({FACING_AIR}), {AIR: air, DOOR: door, stick: sticks})  # noqa: E731
    log, action = TransitionLog(), "approach crafting_table"
    for state in (carrying(90, 1, 4), carrying(88, 1, 8)):
        log.add(action, state, approached(state))
    for blocked in (carrying(80, 1, 0), carrying(82, 1, 0)):
        log.block(action, blocked)  # missed there more often than its luck allows
    log.add(action, carrying(81, 0, 0), approached(carrying(81, 0, 0)))
    facing = lambda thing, state: State(frozenset({Atom("facing", (thing,))}), dict(state.values))  # noqa: E731
    for thing in ("tree", "door"):
        log.add(f"approach {thing}", carrying(90, 1, 4), facing(thing, carrying(90, 1, 4)))
    families = {a: "approach" for a in log.actions()}
    learned = lambda suspected=None: [{str(c) for c in r.conditions} for r in learn_rules(  # noqa: E731
        log, min_support=1, by_chance=[action], suspected=suspected) if r.action == action]
    assert {"(>= (inventory stick) 1)", "(facing air)"} in learned()  # a mark of the map
    suspected = suspicions(log, [action], {DOOR}, families)
    assert learned(suspected) == [{"(facing air)", "(<= (world door) 0)"}]
    assert {a: str(c) for a, c in suspected.items()} == {action: "(<= (world door) 0)",
                                                          "approach tree": "(<= (world door) 0)"}
    assert not [r for r in learn_rules(log, min_support=1, suspected=suspected) if r.action == "approach tree"]
    assert suspicions(log, [action], {AIR}, families) == {}  # a count there in every state suspects nothing


def test_an_action_that_did_nothing_is_suspected_the_same_way():
    """Two rooms, seed 0: the table behind the door from the first map on (before the
    novelty, the KB had no word for the door). The approach missed facing the trader and
    the door, and worked facing air once the door was broken: facing air alone tells them
    apart, and so does the door, which is the rule. An approach of the table already faced
    (nothing to do) is no failure. Seen to work with the door shut on another map (seed 2),
    it is still the door: that map's success is luck the KB cannot tell from a miss."""
    log, action = TransitionLog(), "approach crafting_table"
    log.start_era("initial")
    before_novelty = State(frozenset({FACING_AIR}), {AIR: 90})
    log.add(action, before_novelty, approached(before_novelty))
    log.start_era("two_rooms")
    facing = lambda thing, door: State(frozenset({Atom("facing", (thing,))}), {AIR: 85, DOOR: door})  # noqa: E731
    for thing in ("trader", "door"):
        log.add(action, facing(thing, 1), facing(thing, 1))
    log.add(action, facing("crafting_table", 0), facing("crafting_table", 0))
    log.add(action, room(86, 0), approached(room(86, 0)))
    suspected = suspicions(log, [], {DOOR}, {action: "approach"})
    assert {a: str(c) for a, c in suspected.items()} == {action: "(<= (world door) 0)"}
    rules = [{str(c) for c in r.conditions} for r in learn_rules(log, min_support=1, suspected=suspected)]
    assert rules == [{"(facing air)", "(not (facing crafting_table))", "(<= (world door) 0)"}]
    log.add(action, room(87, 1), approached(room(87, 1)))  # it worked with the door shut, on another map
    assert {a: str(c) for a, c in suspicions(log, [], {DOOR}, {action: "approach"}).items()} == {
        action: "(<= (world door) 0)"}
    log.add(action, room(88, 0), room(88, 0))  # it missed with the door gone: the door is no suspect
    assert suspicions(log, [], {DOOR}, {action: "approach"}) == {}


def test_a_world_before_the_novelty_without_its_entity_suspects_nothing():
    """Fence, seed 4: fences everywhere since the novelty, none before it. That the table
    was approached in a fence-free world is no evidence that breaking every fence would
    do: the rule read so, `(<= (world fence) 0)`, left the table out of reach (0.00)."""
    fence, action = FluentRef("world", ("fence",)), "approach crafting_table"
    log = TransitionLog()
    log.start_era("initial")
    fenceless = State(frozenset({FACING_AIR}), {AIR: 90, fence: 0})
    log.add(action, fenceless, approached(fenceless))
    log.start_era("fence")
    fenced = State(frozenset({FACING_AIR}), {AIR: 70, fence: 12})
    log.add(action, fenced, fenced)
    assert suspicions(log, [], {fence}, {action: "approach"}) == {}
    broken = State(frozenset({FACING_AIR}), {AIR: 71, fence: 0})
    log.add(action, broken, approached(broken))  # in the novelty, with every fence gone: a suspect
    assert {a: str(c) for a, c in suspicions(log, [], {fence}, {action: "approach"}).items()} == {
        action: "(<= (world fence) 0)"}


def test_a_failure_the_kb_foresaw_suspects_nothing():
    """Fence, seed 2: ``select plank`` did nothing wherever no plank was carried, each time
    while fences stood, and worked once they were all broken. The KB's ``select`` needs the
    item carried, so those misses say nothing of fences; read as evidence, they gated every
    select on the fences gone, and the select rules learned under that gate lost their count."""
    fence, plank, action = FluentRef("world", ("fence",)), FluentRef("inventory", ("plank",)), "select plank"
    holding = lambda item, planks, fences: State(  # noqa: E731
        frozenset({Atom("holding", (item,))}), {plank: planks, fence: fences})
    selected = lambda s: State(frozenset({Atom("holding", ("plank",))}), s.values)  # noqa: E731
    log = TransitionLog()
    log.start_era("fence")
    for fences in (16, 14, 12):
        log.add(action, holding("air", 0, fences), holding("air", 0, fences))
    log.add(action, holding("air", 4, 0), selected(holding("air", 4, 0)))
    families = {action: "select"}
    assert {a: str(c) for a, c in suspicions(log, [], {fence}, families).items()} == {action: "(<= (world fence) 0)"}
    carried = lambda a, s: s.values[plank] >= 1  # noqa: E731
    assert suspicions(log, [], {fence}, families, foreseen=lambda a, s: not carried(a, s)) == {}
    log.add(action, holding("air", 2, 9), holding("air", 2, 9))  # a plank carried, fences up, and no select
    assert {a: str(c) for a, c in suspicions(log, [], {fence}, families, foreseen=lambda a, s: not carried(a, s)
                                             ).items()} == {action: "(<= (world fence) 0)"}


def test_a_suspicion_over_a_count_an_action_never_saw_makes_no_error():
    """A family's suspicion reaches an action whose states all predate the suspect (no
    value for the door's count anywhere in them): unknown there, it holds in none of them,
    so covering finds nothing for that action rather than failing on the missing column."""
    log, action = TransitionLog(), "approach tree"
    for air in (90, 88):
        before = State(frozenset({FACING_AIR}), {AIR: air})
        log.add(action, before, State(frozenset({Atom("facing", ("tree",))}), {AIR: air}))
    suspected = {action: Condition(DOOR, "<=", 0)}
    rules = learn_rules(log, min_support=1, suspected=suspected)
    assert not [r for r in rules if r.action == action]

