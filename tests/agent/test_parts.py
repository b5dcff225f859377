"""The agent's parts on their own: monitor, encoding and rewards, the MDP, write-back."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from kb_agent.agent import LearningBudget, QuietReporter, get_method
from kb_agent.agent.detector import Detector
from kb_agent.agent.encoding import Layout, compute_reward, squash
from kb_agent.agent.executors import Cycles, run_policy
from kb_agent.agent.session import Session
from kb_agent.agent.mdp import ExecutorMDP, StartState
from kb_agent.agent.monitor import Failure, FailureKind, check
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.rl import ExecutorTrainer
from kb_agent.agent.writeback import Evidence, learn_operator
from kb_agent.kb import Add, Atom, Delete, Entity, FluentRef, NumericEffect, Num, OperatorMeta, State
from kb_agent.errors import KBAgentError
from kb_agent.learning import DQNConfig, LearnResult
from kb_agent.world import make_env
from tests.conftest import POGOSTICK


def at_tree(kb):
    return kb.apply("approach", ("air", "tree"), kb.task.init)


def test_monitor_kinds(pogostick_kb):
    kb = pogostick_kb
    before = at_tree(kb)
    expected = kb.apply("break", (), before)
    assert check(kb, "break", (), before, expected, any_effect=True) is None
    refused = check(kb, "break", (), before, before, any_effect=False, reason="no rule applies")
    assert refused.kind is FailureKind.PRECONDITION and refused.blocking
    assert "(= (inventory tree_log) 1)" in refused.missing
    logs = FluentRef("inventory", ("tree_log",))
    more = expected.with_changes(values={logs: 2})
    extra = check(kb, "break", (), before, more, any_effect=True)
    assert extra.kind is FailureKind.UNEXPECTED_EFFECT and not extra.blocking
    partial = before.with_changes(values={logs: 1})
    assert check(kb, "break", (), before, partial, any_effect=True).kind is FailureKind.MISSING_EFFECT


def test_compute_reward_is_pure_and_vectorized(pogostick_kb):
    layout = Layout(pogostick_kb)
    before = at_tree(pogostick_kb)
    goal = layout.goal(before, pogostick_kb.apply("break", (), before))
    g = len(layout.features)
    assert layout.goal_dim == 3 * g and goal.at_least.sum() >= 1
    achieved_before = goal.achieved(layout.feature_values(before))
    achieved_after = goal.achieved(layout.feature_values(pogostick_kb.apply("break", (), before)))
    desired = goal.vector()
    batch = compute_reward(np.stack([achieved_before, achieved_after]), np.stack([desired, desired]))
    assert batch.tolist() == [-1.0, 0.0]
    assert compute_reward(achieved_after, desired) == 0.0
    assert desired.tolist() == goal.vector().tolist()  # nothing was changed in place


def test_layout_keeps_its_sizes_when_slots_fill(pogostick_kb):
    kb = pogostick_kb
    kb.slots.capacity.update(entity=4, action=4, goal=2)
    kb.add_action("forward", "initial")
    sizes = Layout(kb).obs_dim, Layout(kb).goal_dim, Layout(kb).n_actions
    kb.add_entity(Entity("axe", "physobj", True, "novelty:x"))
    kb.fill_placeholder("entity", "axe", "novelty:x")
    kb.add_action("approach axe", "novelty:x")
    kb.fill_placeholder("action", "approach axe", "novelty:x")
    layout = Layout(kb)
    assert (layout.obs_dim, layout.goal_dim, layout.n_actions) == sizes
    assert layout.actions.index("approach axe") == 1  # after the one initial action
    assert layout.action_mask(["forward"]).tolist() == [True, False, False, False, False]


def test_hindsight_goals_cover_the_sub_goals_reached(pogostick_kb):
    layout = Layout(pogostick_kb)
    before = at_tree(pogostick_kb)
    goal = layout.goal(before, pogostick_kb.apply("break", (), before))
    later = before.with_changes(values={FluentRef("inventory", ("plank",)): 3})
    achieved = goal.achieved(layout.feature_values(later), start=layout.feature_values(before))
    g = len(layout.features)
    plank = next(i for i, f in enumerate(layout.features) if f and f.symbol == "inventory" and f.entity == "plank")
    assert achieved[g + plank] == 1.0 and achieved[plank] == pytest.approx(float(squash(3)))
    assert compute_reward(achieved, achieved) == 0.0  # relabelled with itself: reached


def test_what_an_operator_costs_is_left_free_in_its_goal(pogostick_kb):
    """craft_pogo_stick from 7 sticks: the goal is the pogo stick, not "at most 3 sticks",
    which a state holding more (sticks crafted on the way) could never reach."""
    kb = pogostick_kb
    layout = Layout(kb)
    ref = lambda item: FluentRef("inventory", (item,))  # noqa: E731
    start = kb.apply("approach", ("air", "crafting_table"), kb.task.init).with_changes(
        values={ref("stick"): 7, ref("plank"): 4, ref("rubber"): 1})
    goal = layout.goal(start, kb.apply("craft_pogo_stick", (), start))
    index = {f.entity: i for i, f in enumerate(layout.features) if f and f.symbol == "inventory"}
    assert goal.at_least[index["pogo_stick"]] == 1.0
    assert not goal.at_most.any()  # sticks, planks and rubber spent are free
    richer = kb.apply("craft_pogo_stick", (), start.with_changes(values={ref("stick"): 11}))
    assert goal.reached(layout.feature_values(richer))
    # an operator that only spends keeps its costs: they are all it does
    spend = kb.apply("craft_stick", (), start)
    assert layout.goal(start, spend).at_least[index["stick"]] == 1.0
    only_costs = start.with_changes(values={ref("plank"): 2})
    assert layout.goal(start, only_costs).at_most[index["plank"]] == 1.0


def test_mdp_masks_an_action_that_did_nothing_until_the_observation_changes(pogostick_kb):
    kb = pogostick_kb
    env, info, detector, state, layout = _facing_a_tree(kb)
    goal = layout.goal(state, kb.apply("craft_plank", (), state.with_changes(
        values={FluentRef("inventory", ("tree_log",)): 1})))
    mdp = ExecutorMDP(env, layout, detector, [(StartState.from_info(info), goal)], max_steps=20, seed=1)
    obs, info = mdp.reset(seed=2)
    craft = layout.actions.index("craft_plank")
    assert info["action_mask"][craft]
    _, _, _, _, info = mdp.step(craft)  # no log yet: nothing happens
    assert not info["world"]["action_effect"] and not info["action_mask"][craft]
    _, _, _, _, info = mdp.step(layout.actions.index("break"))  # a log: the state changed
    assert info["action_mask"][craft]
    assert mdp.reset(seed=3)[1]["action_mask"][craft]  # a new episode forgets


def test_a_no_op_is_masked_where_it_did_nothing_not_wherever_the_facts_are_the_same(pogostick_kb):
    """Where an action works may hang on more than the KB's facts (a sapling planted only with
    free cells all round): refused at one place, it is tried again once the agent turned, with
    the same facts, and masked again when the agent turns back to where it did nothing."""
    kb = pogostick_kb
    env, info, detector, state, layout = _facing_a_tree(kb)
    goal = layout.goal(state, kb.apply("break", (), state))
    mdp = ExecutorMDP(env, layout, detector, [(StartState.from_info({**info, "facing": "air"}), goal)],
                      max_steps=20, seed=1)
    _, info = mdp.reset(seed=2)
    act = {name: layout.actions.index(name) for name in ("break", "left", "right")}
    facts = info["state"]
    _, _, _, _, info = mdp.step(act["break"])  # facing air: nothing to break
    assert not info["world"]["action_effect"] and not info["action_mask"][act["break"]]
    turned = None
    for _ in range(4):  # turn until the facts are the same but the view is not
        _, _, _, _, info = mdp.step(act["left"])
        if info["state"] == facts:
            turned = info
            break
    assert turned is not None and turned["action_mask"][act["break"]]
    _, _, _, _, info = mdp.step(act["right"])  # back where it did nothing
    assert info["state"] == facts and not info["action_mask"][act["break"]]


def test_mdp_resets_to_the_failure_state_and_rewards_the_goal(pogostick_kb):
    kb = pogostick_kb
    env = make_env(POGOSTICK)
    obs, info = env.reset(seed=0, options={"facing": "tree", "inventory": {"plank": 2}})
    detector = Detector(kb)
    for action in info["action_names"]:
        kb.add_action(action, "initial")
    state = detector.state(info)
    layout = Layout(kb)
    goal = layout.goal(state, kb.apply("break", (), state))
    mdp = ExecutorMDP(env, layout, detector, [(StartState.from_info(info), goal)], max_steps=5, seed=1)
    obs, info = mdp.reset(seed=2)
    assert obs["observation"].shape == (layout.obs_dim,) and info["world"]["facing"] == "tree"
    assert info["world"]["inventory"]["plank"] == 2 and not info["is_success"]
    obs, reward, terminated, truncated, info = mdp.step(layout.actions.index("break"))
    assert (reward, terminated) == (0.0, True)
    assert mdp.observation_space.contains(obs)


def test_write_back_follows_sam(pogostick_kb):
    kb = pogostick_kb
    kb.add_entity(Entity("axe", "physobj", True, "novelty:x"))
    before = at_tree(kb)
    first = kb.apply("break", (), before).with_changes(
        add=[Atom("holding", ("axe",))], delete=[Atom("holding", ("air",))],
        values={FluentRef("inventory", ("axe",)): 1})
    second_start = first.with_changes(add=[Atom("facing", ("tree",))], delete=[Atom("facing", ("air",))])
    second = kb.apply("break", (), second_start)
    evidence = Evidence([(before.with_changes(values={FluentRef("inventory", ("axe",)): 0}), first)])
    op = learn_operator(kb, kb.operators["break"], (), evidence, "learned_break_1", "learned:x")
    assert NumericEffect("increase", FluentRef("inventory", ("axe",)), Num(1)) in op.effects
    evidence.add(second_start, second)
    op = learn_operator(kb, kb.operators["break"], (), evidence, "learned_break_1", "learned:x")
    # picking up the axe happened once only: no longer an effect; holding it fits both runs
    assert NumericEffect("increase", FluentRef("inventory", ("axe",)), Num(1)) not in op.effects
    assert Add(Atom("holding", ("axe",))) in op.effects
    assert NumericEffect("increase", FluentRef("inventory", ("tree_log",)), Num(1)) in op.effects
    assert op.meta == OperatorMeta(supersedes="break", support=2)
    kb.add_operator(op)  # the KB accepts it: every symbol is known


def test_a_one_valued_fact_left_open_by_the_runs_takes_its_likeliest_end_value(pogostick_kb):
    """Runs that end facing different things (a trade from 2 steps away) still leave the
    model facing something, or no approach could follow it in a plan."""
    kb = pogostick_kb
    start = at_tree(kb)
    facing = lambda name: start.with_changes(add=[Atom("facing", (name,))],  # noqa: E731
                                             delete=[Atom("facing", ("tree",))])
    evidence = Evidence([(start, facing("wall")), (start, facing("air")), (start, facing("air"))])
    op = learn_operator(kb, kb.operators["break"], (), evidence, "learned_break_1", "learned:x")
    assert Delete(Atom("facing", ("tree",))) in op.effects
    assert Add(Atom("facing", ("air",))) in op.effects and Add(Atom("facing", ("wall",))) not in op.effects
    # holding never changed, and a run ending on one value keeps SAM's add as it was
    assert not any(isinstance(e, Add) and e.atom.predicate == "holding" for e in op.effects)
    evidence = Evidence([(start, facing("wall"))])
    op = learn_operator(kb, kb.operators["break"], (), evidence, "learned_break_1", "learned:x")
    assert [e for e in op.effects if isinstance(e, Add)] == [Add(Atom("facing", ("wall",)))]


def test_runs_of_other_groundings_are_lifted_with_their_own_arguments(pogostick_kb):
    """A learned approach trained toward a tree, then refined from a run toward the table,
    still ends facing ?to: each run is lifted with the arguments whose effects it shows."""
    kb = pogostick_kb
    init = kb.task.init
    to_tree = kb.apply("approach", ("air", "tree"), init)
    to_table = kb.apply("approach", ("tree", "crafting_table"), to_tree)
    evidence = Evidence([(init, to_tree), (to_tree, to_table)])
    op = learn_operator(kb, kb.operators["approach"], ("air", "tree"), evidence, "learned_approach_1", "learned:x")
    assert Add(Atom("facing", ("?to",))) in op.effects and Delete(Atom("facing", ("?from",))) in op.effects
    assert not any(isinstance(e, Add) and e.atom.args != ("?to",) for e in op.effects)


def test_a_ground_delete_never_undoes_the_lifted_add(pogostick_kb):
    """Runs of approach toward a tree, one from facing the crafting table, lifted with the
    failure's arguments (air, tree): the crafting table was faced at a start and never at an
    end, yet the model must not say (not (facing crafting_table)) beside (facing ?to), or no
    plan could ever face the table (the fence, seed 0)."""
    kb = pogostick_kb
    assert kb.operators["approach"].param_names == ("?from", "?to")
    init = kb.task.init
    facing = lambda state, name: state.with_changes(  # noqa: E731
        add=[Atom("facing", (name,))], delete=[a for a in state.atoms if a.predicate == "facing"])
    at_air, at_table = facing(init, "air"), facing(init, "crafting_table")
    evidence = Evidence([(at_air, facing(at_air, "tree")), (at_table, facing(at_table, "tree"))])
    op = learn_operator(kb, kb.operators["approach"], ("air", "tree"), evidence, "learned_approach_1", "learned:x")
    assert Add(Atom("facing", ("?to",))) in op.effects
    assert Delete(Atom("facing", ("crafting_table",))) not in op.effects


def test_each_run_lifts_by_the_grounding_it_was_a_run_of(pogostick_kb):
    """Runs of approach toward a tree that each broke a fence on the way: from facing air they
    are runs of (air, tree), from facing the crafting table of (crafting_table, tree) (nothing
    faced air there to be deleted). Every run gained an air cell; (world ?from) grew only in
    the runs from air, so the model says (world air), not (world ?from)."""
    kb, init = pogostick_kb, pogostick_kb.task.init
    air, fence = FluentRef("world", ("air",)), FluentRef("world", ("fence",))
    kb.add_entity(Entity("fence", "physobj"))
    init = replace(init, values=dict(init.values) | {fence: 3})

    def approach(start: State, to: str) -> State:
        facing = [a for a in start.atoms if a.predicate == "facing"]
        end = start.with_changes(add=[Atom("facing", (to,))], delete=facing)
        return replace(end, values=dict(start.values) | {air: start.values[air] + 1, fence: start.values[fence] - 1})

    at_air, at_table = (init.with_changes(add=[Atom("facing", (name,))],
                                          delete=[a for a in init.atoms if a.predicate == "facing"])
                        for name in ("air", "crafting_table"))
    runs = [(at_air, approach(at_air, "tree")), (at_table, approach(at_table, "tree"))]
    op = learn_operator(kb, kb.operators["approach"], ("air", "tree"), Evidence(runs), "learned_approach_1", "x")
    assert Delete(Atom("facing", ("?from",))) in op.effects and Add(Atom("facing", ("?to",))) in op.effects
    numeric = {e for e in op.effects if isinstance(e, NumericEffect)}
    assert numeric == {NumericEffect("increase", air, Num(1)), NumericEffect("decrease", fence, Num(1))}
    only_from_air = learn_operator(kb, kb.operators["approach"], ("air", "tree"), Evidence(runs[:1]), "a", "x")
    assert NumericEffect("increase", FluentRef("world", ("?from",)), Num(1)) in only_from_air.effects


def test_evidence_survives_saving(pogostick_kb, tmp_path):
    before = at_tree(pogostick_kb)
    evidence = Evidence([(before, pogostick_kb.apply("break", (), before))])
    evidence.save(tmp_path / "e.json")
    assert Evidence.load(tmp_path / "e.json") == evidence
    assert Evidence.load(tmp_path / "missing.json") == Evidence()
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(KBAgentError, match="bad.json"):
        Evidence.load(tmp_path / "bad.json")


@pytest.mark.parametrize("field,value,words", [
    ("total_steps", True, "total_steps must be an integer >= 1"),
    ("success_threshold", "high", "success_threshold must be a number in [0, 1]"),
    ("success_threshold", 1.5, "success_threshold must be in [0, 1]"),
    ("exploration_boost", float("inf"), "exploration_boost must be a finite number > 0"),
    ("action_models", "yes", "action_models must be true or false"),
])
def test_a_bad_budget_value_is_refused_in_one_line(field, value, words):
    with pytest.raises(KBAgentError, match=re.escape(words)):
        LearningBudget(**{field: value})


def test_the_focus_of_a_failed_learned_operator_holds_the_action_of_the_operator_it_supersedes():
    from dataclasses import replace

    from kb_agent.agent import Agent
    from kb_agent.agent.rl import focus

    agent = Agent.from_domain(POGOSTICK)
    kb, store = agent.kb, agent.store
    craft = kb.operators["craft_pogo_stick"]
    kb.add_operator(replace(craft, name="learned_craft_pogo_stick_1", provenance="learned:dynamite",
                            meta=OperatorMeta(supersedes="craft_pogo_stick", support=1)))
    store.add_learned("learned_craft_pogo_stick_1", learner=None, evidence=Evidence(), tasks=[])
    state = kb.task.init
    failure = Failure(FailureKind.MISSING_EFFECT, "learned_craft_pogo_stick_1", (), state, state, state)
    assert store.get("learned_craft_pogo_stick_1").actions(()) == []  # a policy names no actions ahead
    assert "craft_pogo_stick" in focus(kb, store, failure)  # its root's action: the craft it must end with


class _Cycler:
    """A greedy 'policy' caught in a 2-cycle: facing the tree it prefers the table, facing
    the table the tree; its second choice facing the tree is ``break``."""

    def __init__(self, layout, session):
        self.layout, self.session = layout, session
        self.chosen: list[str] = []

    def act(self, obs, action_mask, greedy):
        facing_tree = Atom("facing", ("tree",)) in self.session.state.atoms
        order = (["approach crafting_table", "break"] if facing_tree else ["approach tree"])
        order += [a for a in self.layout.actions if a is not None]
        action = next(self.layout.actions.index(a) for a in order if action_mask[self.layout.actions.index(a)])
        self.chosen.append(self.layout.actions[action])
        return action


def test_a_greedy_policy_whose_input_comes_back_takes_its_next_choice_there(pogostick_kb):
    kb = pogostick_kb
    session = Session(make_env(POGOSTICK), Detector(kb))
    session.reset(seed=0)
    for action in session.info["action_names"]:
        kb.add_action(action, "initial")
    for action in ("approach crafting_table", "approach tree"):  # where the cycle below passes
        session.step(action)
    layout = Layout(kb)
    logs = FluentRef("inventory", ("tree_log",))
    goal = layout.goal(session.state, session.state.with_changes(values={logs: 1}))
    policy = _Cycler(layout, session)
    steps, reached = run_policy(session, policy, layout, goal, max_steps=20)
    # tree, table, tree again: the same input, so the table is masked and break comes next
    assert reached and policy.chosen == ["approach crafting_table", "approach tree", "break"], policy.chosen
    assert steps == 3


def _facing_a_tree(kb):
    """A pogostick world reset facing a tree, its actions known to ``kb``: env, info, detector,
    state, layout."""
    env = make_env(POGOSTICK)
    _, info = env.reset(seed=0, options={"facing": "tree"})
    detector = Detector(kb)
    for action in info["action_names"]:
        kb.add_action(action, "initial")
    return env, info, detector, detector.state(info), Layout(kb)


class _NeverGreedy:
    """A learner whose stop rule is met at once while its greedy runs never reach the goal
    (it turns left for ever): what evaluation's rounds of training on must bound."""

    def __init__(self, left: int):
        self.left, self.exploration_weights, self.asked = left, None, []
        self.config = DQNConfig(total_steps=5_000, exploration_final_eps=0.05)

    def learn(self, env, callback=None, exploration_weights=None):
        self.asked.append(self.config.min_steps)
        env.reset()
        steps = max(self.config.min_steps, 1)
        for _ in range(steps):
            env.step(self.left)
        return LearnResult(steps=steps, episodes=1, reached=True)

    def act(self, obs, action_mask=None, greedy=False):
        return self.left


def test_evaluation_counts_its_greedy_episodes_and_trains_on_in_rounds_as_long(pogostick_kb):
    kb = pogostick_kb
    steps = []
    env, info, detector, state, layout = _facing_a_tree(kb)
    goal = layout.goal(state, kb.apply("break", (), state))
    mdp = ExecutorMDP(env, layout, detector, [(StartState.from_info(info), goal)], max_steps=40, seed=1)
    step, reset, maps = mdp.step, mdp.reset, []
    mdp.step = lambda action: (steps.append(action), step(action))[1]
    mdp.reset = lambda seed=None, options=None: (maps.append(seed), reset(seed=seed, options=options))[1]
    budget = LearningBudget(total_steps=5_000, evidence_episodes=30)
    trainer = ExecutorTrainer(kb, detector, get_method("rapid_her"), budget, None, QuietReporter(), seed=0)
    learner = _NeverGreedy(layout.actions.index("left"))
    record = LearningRecord("initial", "break", None, 100, 1, True, 0.0, [])
    _, rate = trainer.evaluate("initial", learner, mdp, record)
    assert rate == 0.0
    # at 0.99 a greedy test of 30 stops at its first miss (40 steps), so each round trains
    # training_round steps, and the tests count: 100 learned + 40 tested, + 4 x (1,000 + 40) = 4,300,
    # + 700 + 40 = 5,040 >= 5,000: no more
    assert learner.asked == [1_000] * 4 + [700]
    assert len(steps) == 6 * 40 + 4_700 and record.steps == 100 + 4_700
    tests = [m for m in maps if m is not None]  # the greedy tests' resets, not training's
    assert len(tests) == 6 and len(set(tests)) == 6  # each on new maps, not the ones it was trained on to pass


def test_an_action_that_leaves_the_input_as_it_was_is_no_cycle():
    cycles, mask = Cycles(), np.ones(3, dtype=bool)
    here = {"observation": np.zeros(2, dtype=np.float32), "desired_goal": np.ones(1, dtype=np.float32)}
    there = {"observation": np.ones(2, dtype=np.float32), "desired_goal": np.ones(1, dtype=np.float32)}
    cycles.took(here, 0)
    assert cycles.mask(here, mask).all()  # a hidden counter moved on: the same action may come again
    cycles.took(here, 0)
    assert cycles.mask(there, mask).all()
    cycles.took(there, 1)
    assert list(cycles.mask(here, mask)) == [False, True, True]  # back through another input: a cycle


def test_an_executor_refined_trains_on_from_its_weights_exploring_less_whatever_the_method(pogostick_kb):
    import torch

    kb = pogostick_kb
    env, info, detector, state, layout = _facing_a_tree(kb)
    tasks = [(StartState.from_info(info), layout.goal(state, kb.apply("break", (), state)))]
    budget = LearningBudget(total_steps=50)  # before learning starts: the weights stay as they came
    trainer = ExecutorTrainer(kb, detector, get_method("rapid_her"), budget, None, QuietReporter(), seed=0)
    first, _, _ = trainer.train("initial", 0, layout, tasks, env, None, transfer=False, weights=None)
    fresh, _, _ = trainer.train("initial", 1, layout, tasks, env, first, transfer=False, weights=None)
    refined, _, _ = trainer.train("initial", 1, layout, tasks, env, first, transfer=False, weights=None, refine=True)
    same = lambda a, b: all(torch.equal(x, y) for x, y in zip(a.state_dict().values(), b.state_dict().values()))
    assert same(refined, first) and not same(fresh, first)  # rapid_her has no transfer, refinement does
    assert refined.config.exploration_initial_eps == DEFAULTS.refine_epsilon < fresh.config.exploration_initial_eps == 1.0


def test_an_attempt_that_fell_short_is_trained_on_by_the_next(planner):
    """Nothing an attempt learned is lost: where RL fell short of the threshold (the KB left
    as it was), the next attempt on the same failure starts from its learner, exploring as a
    refinement does (crowded saplings: 0.85, then 0.93 training success, each attempt from
    scratch)."""
    from kb_agent.agent import Agent

    agent = Agent.from_domain(POGOSTICK, method="rapid_dqn", planner=planner,
                              budget=LearningBudget(total_steps=300, action_models=False))
    calls, train = [], agent.trainer.train

    def spy(label, attempt, layout, tasks, env, previous, transfer, weights, stop=None, refine=False, **kw):
        learner, result, mdp = train(label, attempt, layout, tasks, env, previous, transfer, weights, stop, refine, **kw)
        calls.append((previous, refine, learner, result.reached))
        return learner, result, mdp

    agent.trainer.train = spy
    agent.enter_novelty("axe_to_break")
    env = make_env(POGOSTICK, ["axe_to_break"])
    for seed in range(2):
        agent.run_episode(env, seed=seed)
    assert len(calls) == 2 and not any(reached for *_, reached in calls)  # 300 steps: too few for break
    assert calls[0][0] is None and not calls[0][1]
    assert calls[1][0] is calls[0][2] and calls[1][1]


class _Asked:
    """A policy that turns left, and counts how often it was asked."""

    def __init__(self, action: int):
        self.action, self.asked = action, 0

    def act(self, obs, action_mask=None, greedy=False):
        self.asked += 1
        return self.action


def test_a_learned_executor_tries_the_operator_it_repairs_first(pogostick_kb):
    """Written back after the world refused its operator, a learned executor first takes
    that operator's own actions, and its policy acts only where they did not reach the goal:
    the repair is for where the known skill is refused (fence: a tree behind fences), not
    for where it still works (the crafting table in the open)."""
    from kb_agent.agent.executors import LearnedExecutor

    kb = pogostick_kb
    session = Session(make_env(POGOSTICK), Detector(kb))
    session.reset(seed=0)
    for action in session.info["action_names"]:
        kb.add_action(action, "initial")
    policy = _Asked(Layout(kb).action_index["left"])
    executor = LearnedExecutor(kb, "approach", policy, "approach", max_steps=3, first=("approach {to}",))
    outcome = executor.run(session, ("air", "crafting_table"))
    assert outcome.completed and outcome.steps == 1 and policy.asked == 0
    assert session.info["facing"] == "crafting_table"

    session.reset(seed=0, options={"world": {"tree": 0}})  # nothing to approach: refused, then the policy
    outcome = executor.run(session, ("air", "tree"))
    assert not outcome.completed and outcome.steps == 1 + 3 and policy.asked == 3
    assert [t.action for t in session.transitions[-4:]] == ["approach tree", "left", "left", "left"]
    plain = LearnedExecutor(kb, "approach", policy, "approach", max_steps=3)  # no `first`: the policy alone
    assert plain.run(session, ("air", "crafting_table")).steps == 3 and policy.asked == 6


def test_an_amount_search_stops_one_doubling_past_the_most_ever_seen():
    """A world that supplies without end never puts a context out of reach: the doubling
    stops past twice the most seen, and what is left between is bisected."""
    from kb_agent.agent.amounts import Search
    from kb_agent.agent.sources import ProbeOutcome

    search, tried = Search(), []
    while (step := search.next_step(most=6)) is not None:
        tried.append(step)
        search.observe(step, ProbeOutcome(True, False))  # reached, refused
    assert tried == [1, 2, 4, 5, 6]
    unbounded = Search()
    for step in (1, 2, 4, 8):
        assert unbounded.next_step() == step
        unbounded.observe(step, ProbeOutcome(True, False))
    assert unbounded.next_step() == 16


def test_a_part_moves_only_from_an_entity_none_stood_of_when_the_episode_began():
    """No crafting table now: where none stood at the episode's start either, its operators
    are tried facing each other entity (the known ones too, nothing new being there); where
    one stood and the agent's own steps took it, none is."""
    from dataclasses import replace

    from kb_agent.agent import Agent
    from kb_agent.agent.roles import role_probes
    from kb_agent.kb import FluentRef

    agent = Agent.from_domain("trading")
    kb, init = agent.kb, agent.kb.task.init
    table = FluentRef("world", ("crafting_table",))
    none = replace(init, values=dict(init.values) | {table: 0})
    moved = role_probes(kb, agent.store, none, set(), "world", "inventory", start=none)
    assert {p.gone for p in moved} == {"crafting_table"} and "trader" in {p.new for p in moved}
    assert not role_probes(kb, agent.store, none, set(), "world", "inventory", start=init)
