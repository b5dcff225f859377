"""Recovery by experiments (the infogain method) and the diagnosis of an impasse with no plan."""

from __future__ import annotations

from dataclasses import replace

import pytest

from kb_agent.agent import Agent, LearningBudget
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.reachability import unreachable
from kb_agent.agent.monitor import FailureKind
from kb_agent.kb import And, Compare, Entity, Equals, FluentRef, Num, Or, conjuncts
from kb_agent.pddl import format_operator, read_dir
from kb_agent.planning import PlanCache, Planner
from kb_agent.world import make_env


def test_axe_is_recovered_by_experiments_with_no_rl(planner):
    """From a real env run: the failed break, three experiments (break facing the new axe,
    break facing a tree, break facing a tree holding the axe), a plan, the goal."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner,
                              budget=LearningBudget(total_steps=2_000))
    agent.enter_novelty("axe_to_break")
    result = agent.run_episode(make_env("pogostick", ["axe_to_break"]), seed=5)
    [record] = agent.records
    assert result.success and record.closed_by == "experiments" and record.steps == 0  # no RL step
    assert 1 <= record.experiments <= 10 and result.steps < 100
    fells = [agent.kb.operators[n] for n in result.learned if "tree_log" in str(agent.kb.operators[n].effects)]
    assert fells and all("(holding axe)" in str(op.precondition) for op in fells)
    assert not agent.kb.operators["break"].enabled
    again = agent.run_episode(make_env("pogostick", ["axe_to_break"]), seed=6, learn=False)
    assert again.success  # the KB now plans the task from a fresh map


@pytest.mark.parametrize("novelty,gone,new", [("new_workbench", "crafting_table", "workbench"),
                                               ("pine_forest", "tree", "pine")])
def test_a_role_moved_to_a_new_entity_is_recovered_from_no_plan(planner, novelty, gone, new):
    """From a real env run: the entity the KB's operators need is gone, so no plan exists
    from the start; the impasse is diagnosed, role experiments try the KB's operators with
    the new entity in its place, and the observed operators make the task plannable, with
    no RL step."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner,
                              budget=LearningBudget(total_steps=2_000))
    agent.enter_novelty(novelty)
    env = make_env("pogostick", [novelty])
    result = agent.run_episode(env, seed=3)
    [record] = agent.records
    assert result.success and record.failed_operator == "no plan" and record.closed_by == "experiments"
    assert record.steps == 0 and result.steps < 100
    assert record.diagnosis is not None and record.diagnosis.failure is None  # an impasse, diagnosed
    learned = [agent.kb.operators[n] for n in record.operators]
    assert any(f"(facing {new})" in str(op.precondition) for op in learned)
    assert not any(f"(facing {gone})" in str(op.precondition) for op in learned)
    again = agent.run_episode(env, seed=4, learn=False)
    assert again.success  # the KB now plans the task from a fresh map


def test_no_plan_is_diagnosed_with_what_nothing_produces(pogostick_kb):
    kb = pogostick_kb
    kb.disable_operator("craft_plank", "test")  # planks now have no source
    missing, roots = unreachable(kb, kb.task.init)
    assert missing == ["(inventory pogo_stick) up"]
    assert roots == ["(inventory plank) up"]  # what alone would let it be reached, nothing else


def test_no_plan_names_the_gone_station_not_every_entity_none_is_carried_of(pogostick_kb):
    """No crafting table on the map: the operators that need one are blocked, and so are the
    approaches of things never on the map (none is carried of them either); only the table,
    which alone would let the goal be reached, is named."""
    kb = pogostick_kb
    init = kb.task.init
    no_table = replace(init, values=dict(init.values) | {FluentRef("world", ("crafting_table",)): 0})
    missing, roots = unreachable(kb, no_table)
    assert missing == ["(inventory pogo_stick) up"]
    assert roots == ["(world crafting_table) up"]


def test_a_reachable_goal_has_nothing_missing():
    kb = read_dir("pogostick")
    assert unreachable(kb, kb.task.init) == ([], [])


def test_a_one_transition_effect_change_is_adopted_with_no_rl(planner):
    """From a real env run: a tree now gives 2 logs. The first break is a surprise (an effect
    the KB did not predict); the models are revised at once, the rule that explains it
    replaces the KB's break, and the next plan counts on 2 logs a tree, with no RL step."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner,
                              budget=LearningBudget(total_steps=2_000))
    agent.enter_novelty("double_logs")
    env = make_env("pogostick", ["double_logs"])
    first = agent.run_episode(env, seed=0)
    [record] = agent.records
    assert first.success and record.closed_by == "surprise" and record.steps == 0
    [name] = record.operators
    assert "(increase (inventory tree_log) 2)" in format_operator(agent.kb.operators[name])
    assert not agent.kb.operators["break"].enabled
    again = agent.run_episode(env, seed=1, learn=False)
    assert again.success  # and the KB now predicts what felling a tree does
    assert not [f for f in again.failures if f.operator in (name, "break")]


@pytest.mark.parametrize("novelty,action,amount", [("heavy_pogo", "craft_pogo_stick", "(inventory stick) 8"),
                                                    ("heavy_tap", "craft_tree_tap", "(inventory plank) 8")])
def test_a_higher_requirement_is_found_by_an_amount_experiment(planner, novelty, action, amount):
    """From a real env run: an action now takes more of an ingredient than the KB says.
    Where the plan has too little at hand, it does nothing where the KB's precondition holds
    and nothing new is there to try: the amount search gathers more and more of what it
    consumes (a few experiments: 5, 6, then 8 sticks, after the items at hand were each tried
    held), and the one transition where it works shows how much it takes. Where the plan happens to
    carry enough (the tap's 8 planks on the way to the stick's), the action works with a
    surprise that shows it. Either way, no RL step."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner,
                              budget=LearningBudget(total_steps=2_000))
    agent.enter_novelty(novelty)
    env = make_env("pogostick", [novelty])
    result = agent.run_episode(env, seed=2)
    [record] = [r for r in agent.records if any(agent.kb.operators[n].meta.action == action for n in r.operators)]
    assert result.success and record.steps == 0
    assert (record.closed_by, record.failed_operator) == ("experiments", action) and 1 <= record.experiments <= 10 \
        or record.closed_by == "surprise" and record.experiments == 0
    learned = [agent.kb.operators[n] for n in record.operators if agent.kb.operators[n].meta.action == action]
    assert learned and all(f"(>= {amount})" in format_operator(op) for op in learned)
    again = agent.run_episode(env, seed=3, learn=False)
    assert again.success  # the KB now plans the task from a fresh map


def test_the_same_failure_after_a_recovery_is_escalated(planner, monkeypatch):
    """From a real env run: a recovery that claims to close a gap but changes nothing meets
    the same failure at the same step from the same state; the second time, the agent
    escalates (experiments and action models, which 'closed' it, are skipped for RL)."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    calls = []

    def recover(label, failure, infos, env, session=None, escalate=False):
        calls.append((failure.operator, escalate))
        return len(calls) < 3  # "closed", twice, with the KB unchanged

    monkeypatch.setattr(agent.recovery, "recover", recover)
    agent.enter_novelty("axe_to_break")
    agent.run_episode(make_env("pogostick", ["axe_to_break"]), seed=0)
    assert calls[:2] == [("break", False), ("break", True)]


FLAKY = """
name: flaky_planks
description: Crafting planks works half the time; a miss changes nothing.
world: pogostick
rules:
  change:
    craft_plank: {chance: 0.5}
ground_truth:
  changed_rules: [craft_plank]
  expected_failure: null
  failure_kind: none
"""


def test_a_miss_of_an_action_that_works_by_chance_is_tried_again(planner, tmp_path):
    """From a real env run: craft_plank now works half the time. Once the agent has seen it
    work and miss from one state, a miss is chance, not a gap: the rules for it are learned
    from where it worked, and the agent replans (FF-Replan), with no RL step; learning off,
    an episode with misses still reaches the goal."""
    path = tmp_path / "flaky_planks.yaml"
    path.write_text(FLAKY)
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    agent.run_episode(make_env("pogostick"), seed=0)
    agent.enter_novelty("flaky_planks")
    env = make_env("pogostick", [path])
    results = [agent.run_episode(env, seed=10 + k) for k in range(3)]
    assert all(r.success for r in results) and all(r.steps == 0 for r in agent.records)  # no RL
    assert "craft_plank" in agent.models.chance
    missed = [r for r in (agent.run_episode(env, seed=100 + k, learn=False) for k in range(10))
              if any(f.reason == "no rule applies" and "craft_plank" in f.operator for f in r.failures)]
    assert any(r.success for r in missed)


def test_a_surprise_rule_that_leaves_no_plan_goes_beside_the_operator(planner):
    """From a real env run: lucky_break, seed 0. A break dropped two logs (by chance, one
    time in five) while a sapling was held; the rule read from it needs a sapling, and in
    break's place it left no plan (a sapling comes from a break). It goes beside break."""
    from kb_agent import seeds

    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=300))
    agent.enter_novelty("lucky_break")
    env = make_env("trading", ["lucky_break"])
    for k in range(3):
        agent.run_episode(env, seed=seeds.learning_episode(0, 1, k))
    surprises = [r for r in agent.records if r.closed_by == "surprise" and r.failed_operator == "break"]
    assert surprises and agent.kb.operators["break"].enabled
    assert planner.solve(agent.kb).solved
    assert agent.run_episode(env, seed=seeds.evaluation_episode(0, 1, 0), learn=False).success


def test_a_chance_action_that_keeps_missing_from_one_state_is_a_gap(planner):
    """From a real env run: two rooms, seed 3. On the first map every target is on the
    agent's side and `approach crafting_table` works; on the next the table is behind the
    wall, and the same step from the same KB state misses: to the action models, chance.
    Taken for luck, it was replanned 12 times and nothing was learned; missed 5 times, it
    is a gap, and recovery takes it."""
    from kb_agent import seeds

    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=300))
    agent.enter_novelty("two_rooms")
    env = make_env("trading", ["two_rooms"])
    assert agent.run_episode(env, seed=seeds.learning_episode(3, 1, 0)).success
    result = agent.run_episode(env, seed=seeds.learning_episode(3, 1, 1))
    chance = [f for f in result.failures if f.operator == "approach" and f.reason == "no path"]
    assert chance and "approach crafting_table" in agent.models.chance
    assert agent.records and agent.records[0].failed_operator == "approach"


def test_a_step_that_missed_where_it_once_worked_is_tried_again_before_learning(planner):
    """From a real env run: the busy trader trades half the time. The first miss of `trade`
    (from the very state where it always worked) is repeated before anything is learned; the
    repeat works on some try, so the miss is chance: no RL step, and the agent replans."""
    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    assert agent.run_episode(make_env("trading"), seed=0).success
    agent.enter_novelty("busy_trader")
    env = make_env("trading", ["busy_trader"])
    results = [agent.run_episode(env, seed=20 + k) for k in range(4)]
    assert all(r.success for r in results) and all(r.steps == 0 for r in agent.records)  # no RL
    assert "trade" in agent.models.chance
    missed = [r for r in (agent.run_episode(env, seed=200 + k, learn=False) for k in range(8))
              if any(f.operator == "trade" for f in r.failures)]
    assert missed and all(r.success for r in missed)


def test_a_target_that_walked_off_is_approached_again_before_anything_is_learned(planner):
    """NovelGym's moving_traders: the trader walks at random, and is often gone by the step
    after `approach trader`. That approach once faced it from the same state, so it is tried
    again from where the agent stands (approach from air now), and nothing is learned by RL."""
    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    assert agent.run_episode(make_env("trading"), seed=0).success
    agent.enter_novelty("wandering_trader")
    env = make_env("trading", ["wandering_trader"])
    results = [agent.run_episode(env, seed=20 + k) for k in range(4)]
    assert any((f.operator, f.kind) == ("approach", FailureKind.MISSING_EFFECT) for r in results for f in r.failures)
    assert all(r.success for r in results) and all(r.steps == 0 for r in agent.records)  # no RL
    # learning off, the trader is approached again as long as the plans last, as FF-Replan
    # does: on the first map where it walks off more often than a learning episode replans,
    # a later plan still catches it
    for seed in range(400, 480):
        result = agent.run_episode(env, seed=seed, learn=False)
        if result.plans > DEFAULTS.replans:
            break
    assert result.plans > DEFAULTS.replans, "no map made the trader walk off that often: the test proved nothing"
    assert result.success, seed


def test_a_state_an_experiment_shows_joins_the_kb_and_what_it_changed_is_tried_again(planner):
    """From a real env run (NovelGym's mi_cantplan): no trees, and the trader gives logs on
    every second interaction. The first `interact` shows a state no one had a name for (the
    trader greeted): it joins the KB at once, the contexts before it count as untried, and
    both rules are found, by experiments alone; learning off, the agent plans with them."""
    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=300))
    agent.run_episode(make_env("trading"), seed=0)
    agent.enter_novelty("trader_logs_no_trees")
    env = make_env("trading", ["trader_logs_no_trees"])
    assert all(agent.run_episode(env, seed=10 + k).success for k in range(3))
    assert "greeted" in agent.kb.predicates and all(r.steps == 0 for r in agent.records)  # no RL
    interact = [op for op in agent.kb.enabled_operators() if op.meta.action == "interact"]
    assert len(interact) == 2  # greet, then trade logs
    assert all(agent.run_episode(env, seed=300 + k, learn=False).success for k in range(5))


def test_a_retry_whose_effect_the_kb_cannot_see_is_no_success(planner):
    """Raw latex: the tap now gives latex, which the KB has no word for, so its state does
    not change, as when the world refuses. Tried again, the env said something changed, and
    that was taken for the step working by chance: the episode replanned the tap 12 times
    and nothing was learned. The step worked only if what it said came."""
    from kb_agent import seeds

    agent = Agent.from_domain("pogostick", method="infogain", planner=planner, budget=LearningBudget(total_steps=500))
    assert agent.run_episode(make_env("pogostick"), seed=seeds.learning_episode(0, 0, 0)).success
    agent.enter_novelty("raw_latex")
    result = agent.run_episode(make_env("pogostick", ["raw_latex"]), seed=seeds.learning_episode(0, 1, 0))
    assert result.success and agent.records and "latex" in agent.kb.entities
    assert any(op.meta.action == "cure" for op in agent.kb.enabled_operators())


def test_a_target_behind_a_door_is_reached_by_experiments_that_open_it(planner):
    """From a real env run: two rooms, seed 3, the map on which the table is behind the
    door. Blocked from one state after another (each block leaves the luck count, so the
    next is found as fast), the planner runs out of plans; `approach door`, a new action
    never tried, is tried, then `break` facing the door, then the blocked step with the
    door gone. Its rule is read from the new thing first: the table is approached where the
    door is gone, not where sticks happen to be carried. `approach` stays, with what blocked
    the table as the safe guess for every target but the door (how the door is reached)."""
    from kb_agent import seeds

    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=300))
    agent.enter_novelty("two_rooms")
    env = make_env("trading", ["two_rooms"])
    assert agent.run_episode(env, seed=seeds.learning_episode(3, 1, 0)).success
    assert agent.run_episode(env, seed=seeds.learning_episode(3, 1, 1)).success
    closed = [r for r in agent.records if r.closed_by == "experiments" and r.failed_operator == "approach"]
    assert closed and all(r.steps == 0 for r in agent.records)  # no RL
    table = [agent.kb.operators[n] for n in closed[0].operators
             if agent.kb.operators[n].meta.action == "approach crafting_table"]
    assert table and "(<= (world door) 0)" in str(table[0].precondition)
    approach = agent.kb.operators["approach"]
    assert approach.enabled and "(or (= ?to door) (<= (world door) 0))" in str(approach.precondition)


def test_a_gate_answers_the_narrowing_of_a_target_it_explains(tmp_path):
    """From a real env run: two rooms, seed 2. On the first map the tree is behind the door;
    the experiments open it but get a log from a sapling planted on the agent's side, so
    `approach` is narrowed away from trees only. On the next map the table is behind the
    door and is approached once it is open: the door's gate now explains the trees too, and
    their narrowing goes (else no tree could be approached again: no plan on the third map).
    The plans are those of ENHSP's complete MRP search tried first: with its pruned one
    first, the door's gate is learned at once on seeds 0-11, and no narrowing comes."""
    from kb_agent import seeds

    planner = Planner(timeout=30, cache=PlanCache(tmp_path / "plans"))
    first, *rest = planner.profile.searches
    planner.profile = replace(planner.profile, searches=(*rest[:1], first, *rest[1:]))
    assert planner.profile.searches[0] == "-planner sat-hmrp"
    agent = Agent.from_domain("trading", method="infogain", planner=planner, budget=LearningBudget(total_steps=300))
    agent.enter_novelty("two_rooms")
    env = make_env("trading", ["two_rooms"])
    assert agent.run_episode(env, seed=seeds.learning_episode(2, 1, 0)).success
    assert "(not (= ?to tree))" in str(agent.kb.operators["approach"].precondition)
    assert agent.run_episode(env, seed=seeds.learning_episode(2, 1, 1)).success
    approach = str(agent.kb.operators["approach"].precondition)
    assert "(not (= ?to tree))" not in approach and "(or (= ?to door) (<= (world door) 0))" in approach
    assert all(r.steps == 0 for r in agent.records)  # no RL
    assert all(agent.run_episode(env, seed=seeds.evaluation_episode(2, 1, k), learn=False).success for k in range(3))


def test_a_miss_the_kbs_operator_foresaw_is_foreseen_whatever_its_gate(planner):
    """``select plank`` with no plank carried did nothing, as the KB's ``select`` says: a
    foreseen miss, no evidence of what the novelty blocks. With a plank carried it is not,
    even where a gate on the new entity (the fences up) says the select could not work: the
    gate is what is being learned, not what was known."""
    agent = Agent.from_domain("pogostick", method="infogain", planner=planner)
    info = make_env("pogostick").reset(seed=0)[1]
    agent.meet(info)
    inquiry, kb = agent.recovery.inquiry, agent.kb
    kb.add_entity(Entity("fence", "physobj", constant=True))
    state = agent.detector.state(info)
    plank, fences = FluentRef("inventory", ("plank",)), FluentRef("world", ("fence",))
    foreseen = inquiry._foreseen({"select plank": "select"}, {"fence"})
    assert foreseen("select plank", state.with_changes(values={plank: 0}))
    assert not foreseen("select plank", state.with_changes(values={plank: 2}))
    select = kb.operators["select"]
    gate = Or((Equals("?item", "fence"), Compare("<=", fences, Num(0))))
    kb.replace_operator("select", replace(select, precondition=And((*conjuncts(select.precondition), gate))))
    fenced = state.with_changes(values={plank: 2, fences: 3})
    assert not kb.applicable("select", ("air", "plank"), fenced)  # the gate shuts it
    assert not inquiry._foreseen({"select plank": "select"}, {"fence"})("select plank", fenced)
    assert inquiry._foreseen({"select plank": "select"}, set())("select plank", fenced)  # as a known need, it is
