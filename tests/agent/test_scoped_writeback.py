"""A failure of a grounding the world has no action for is learned for that grounding only.

Fire, seed 3: a plan stepped ``approach tree air``, which the world refused. RL learned to
turn away, and the executor was written back for every ``approach``: from then on each
approach toward a tree or the table ran a policy trained to face air.
"""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np

from kb_agent.agent import Agent
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import Reserve
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.mdp import ExecutorMDP, StartState
from kb_agent.agent.monitor import check
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.writeback import Evidence, failure_scope, learn_operator, narrowed, remodel
from kb_agent.kb import And, Atom, Compare, Equals, FluentRef, Not, Num
from kb_agent.experiments.probes import refused_maps
from kb_agent.experiments.runner import StepCounter
from kb_agent.pddl import format_domain
from kb_agent.world import make_env
from tests.conftest import POGOSTICK


def facing(state, name):
    return state.with_changes(add=[Atom("facing", (name,))],
                              delete=[a for a in state.atoms if a.predicate == "facing"])


def test_the_scope_is_the_arguments_an_action_the_world_does_not_have_names(pogostick_kb):
    approach, known = pogostick_kb.operators["approach"], {"approach tree", "approach crafting_table", "break"}
    assert failure_scope(approach, ("tree", "air"), ["approach air"], known) == {"?to": "air"}
    assert failure_scope(approach, ("air", "tree"), ["approach tree"], known) == {}  # refused: maybe the state's
    assert failure_scope(approach, ("tree", "air"), ["approach air"], set()) == {}  # no first contact yet
    assert failure_scope(pogostick_kb.operators["break"], (), ["break"], known) == {}


def test_a_scoped_operator_stands_for_its_grounding_and_the_narrowed_one_for_the_rest(pogostick_kb):
    kb = pogostick_kb
    at_tree = facing(kb.task.init, "tree")
    scope = {"?to": "air"}
    approach = kb.operators["approach"]
    op = learn_operator(kb, approach, ("tree", "air"), Evidence([(at_tree, facing(at_tree, "air"))]),
                        "learned_approach_air_1", "learned:x", scope)
    rest = narrowed(approach, scope)
    assert op.applicable(("tree", "air"), at_tree) and not op.applicable(("tree", "crafting_table"), at_tree)
    assert rest.applicable(("tree", "crafting_table"), at_tree) and not rest.applicable(("tree", "air"), at_tree)
    assert Atom("facing", ("?to",)) in {e.atom for e in op.effects if hasattr(e, "atom")}
    kb.add_operator(op)
    kb.replace_operator("approach", rest, "learned:x")
    # refined from a run from facing the table, it keeps its scope and no exclusion of it
    at_table = facing(kb.task.init, "crafting_table")
    new = remodel(kb, op.name, ("tree", "air"), Evidence([(at_tree, facing(at_tree, "air")),
                                                          (at_table, facing(at_table, "air"))]))
    assert Equals("?to", "air") in new.precondition.parts and Not(Equals("?to", "air")) not in new.precondition.parts
    assert new.applicable(("crafting_table", "air"), at_table) and new.meta.support == 2
    assert "(:requirements" in format_domain(kb) and ":equality" in format_domain(kb)


def _write_back_after(agent, failed_args):
    """What recovery writes back after RL learned ``approach`` under ``failed_args``."""
    kb = agent.kb
    env = make_env(POGOSTICK)
    agent.meet(env.reset(seed=0)[1])  # first contact: the world's actions are known
    start = facing(kb.task.init, failed_args[0])
    failure = check(kb, "approach", failed_args, start, start, any_effect=False, reason="")
    record = LearningRecord("fire", "approach", None, 100, 3, True, 0.1, [], evaluation=1.0)
    return agent.recovery._write_back("fire", failure, object(),
                                      Evidence([(start, facing(start, failed_args[1]))]), [], record)


def test_a_grounding_the_world_has_no_action_for_is_learned_apart_and_the_rest_kept(planner):
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    op = _write_back_after(agent, ("tree", "air"))
    kb = agent.kb
    assert "approach air" not in kb.actions
    assert op.name == "learned_approach_air_1" and kb.operators["approach"].enabled
    # the world's task is still planned with approach; facing air, with the learned one
    plan = planner.solve(kb)
    assert plan.solved, plan.message
    assert {s.operator for s in plan.plan if "approach" in s.operator} == {"approach"}
    trees = FluentRef("world", ("tree",))  # facing air by turning away, not by breaking the tree
    kb.set_task(replace(kb.task, goal=And((Atom("facing", ("air",)),
                                           Compare(">=", trees, Num(kb.task.init.values[trees]))))))
    plan = planner.solve(kb, init=facing(kb.task.init, "tree"))
    assert plan.solved and [s.operator for s in plan.plan] == ["learned_approach_air_1"], plan.message


def test_a_grounding_the_world_refused_is_learned_for_every_grounding(planner):
    """Toward a tree behind a door, a fence, or out of reach: the state, not the arguments,
    may be why; the executor stands for every approach, refined where it fails."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    op = _write_back_after(agent, ("crafting_table", "tree"))
    assert op.name == "learned_approach_1" and not agent.kb.operators["approach"].enabled
    assert not any(isinstance(c, Equals) for c in op.precondition.parts)


def _sibling_tasks(agent, failed_args):
    kb = agent.kb
    info = make_env(POGOSTICK).reset(seed=0)[1]
    agent.meet(info)
    start = facing(agent.detector.state(info), failed_args[0])
    failure = check(kb, "approach", failed_args, start, start, any_effect=False, reason="")
    first = StartState.from_info({**info, "facing": failed_args[0]})
    layout = Layout(kb)
    goal = layout.goal(start, kb.apply("approach", failed_args, start))
    plan = agent.planner.solve(kb, init=agent.detector.state(info)).plan
    return kb, start, first, agent.recovery.practice.siblings(layout, failure, first, goal, start, (info, info, info), plan)


def test_an_executor_that_stands_for_every_approach_is_trained_on_every_target(planner):
    """Fence, seed 0: trained to face a tree from where it failed, the executor written back
    for every ``approach`` then failed toward the table on 42 of 100 maps, and toward a tree
    from the table on 3 (with the plans of the time): so it is trained toward every target
    from the start, and on each approach of the plan from where the plan stands then."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    kb, start, first, tasks = _sibling_tasks(agent, ("air", "tree"))
    layout = Layout(kb)
    targets = sorted(a.split()[1] for a in kb.actions if a.startswith("approach ") and a != "approach tree"
                     and kb.applicable("approach", ("air", a.split()[1]), start))
    assert "crafting_table" in targets
    from_start = [layout.goal(start, kb.apply("approach", ("air", t), start)).vector().tobytes() for t in targets]
    here = [(s, g) for s, g in tasks if replace(s, first=()) == first]
    assert sorted(g.vector().tobytes() for s, g in here) == sorted(from_start)
    # each where its own grounding, tried first as the written-back executor does, falls short
    assert sorted(s.first for s, _ in here) == sorted((f"approach {t}",) for t in targets)
    # the plan's own approaches, each from where the plan stands then (one from the table at least)
    faced = lambda goal: tuple(np.flatnonzero((goal.at_least > 0) & (goal.targets > 0)))  # noqa: E731
    later = {(s.facing, faced(g)) for s, g in tasks if replace(s, first=()) != first}
    plan = agent.planner.solve(kb, init=start).plan
    steps = {tuple(s.args) for s in plan if s.operator == "approach"}
    assert any(frm != "air" for frm, _ in steps)
    assert later == {(frm, faced(layout.goal(start, facing(start, to)))) for frm, to in steps}
    assert all(s.inventory.keys() == first.inventory.keys() for s, _ in tasks)  # what the world can set up


def test_a_task_with_a_first_try_begins_where_the_try_falls_short(planner):
    """The policy of an executor that tries the refused operator's action first is used only
    where that try falls short: its episodes begin after the try, on maps where the try does
    not reach the goal; where it reaches it on every map drawn, the start is set up as before.
    Each try is an env step, counted as any other; the greedy test takes maps as they come."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    kb = agent.kb
    info = make_env(POGOSTICK).reset(seed=0)[1]
    agent.meet(info)
    layout = Layout(kb)
    start = StartState.from_info({**info, "facing": "air"})
    at_air = facing(agent.detector.state(info), "air")
    to_table = layout.goal(at_air, kb.apply("approach", ("air", "crafting_table"), at_air))
    world = StepCounter(make_env(POGOSTICK))
    short = ExecutorMDP(world, layout, agent.detector, [(replace(start, first=("approach tree",)), to_table)],
                        max_steps=5, seed=0)
    _, out = short.reset(seed=0)
    assert out["world"]["facing"] == "tree" and not out["is_success"] and world.counts.steps == 1
    works = ExecutorMDP(world, layout, agent.detector, [(replace(start, first=("approach crafting_table",)), to_table)],
                        max_steps=5, seed=0)
    _, out = works.reset(seed=0)
    assert out["world"]["facing"] == "air" and not out["is_success"]  # set up as before, without the try
    assert world.counts.steps == 1 + DEFAULTS.first_maps  # a try on each map drawn
    short.first_maps = 0  # the greedy test's maps, as they come (rl.collect_evidence)
    _, out = short.reset(seed=0)
    assert out["world"]["facing"] == "air" and world.counts.steps == 1 + DEFAULTS.first_maps


class _Maps(gym.Wrapper):
    """A world whose resets take the given maps in turn, whatever seed is asked for."""

    def __init__(self, env, maps):
        super().__init__(env)
        self.maps = list(maps)

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=self.maps.pop(0), options=options)


def test_a_map_where_the_first_try_works_is_drawn_again(planner):
    """Fence: on a map where the table has a path the try reaches the goal, so the map is
    drawn again; on the next, the table in a pocket of fences, the try falls short and the
    episode begins there, where the policy will be used. One try per map, each counted."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    world = make_env(POGOSTICK, ["fence"])
    pocket = refused_maps(world, "approach crafting_table", 1)[0]
    open_map = next(seed for seed in range(50) if world.step(world.reset(seed=seed)[1]["action_names"].index(
        "approach crafting_table"))[4]["action_effect"])
    info = world.reset(seed=open_map)[1]
    agent.meet(info)
    layout = Layout(agent.kb)
    at_air = facing(agent.detector.state(info), "air")
    to_table = layout.goal(at_air, agent.kb.apply("approach", ("air", "crafting_table"), at_air))
    start = replace(StartState.from_info({**info, "facing": "air"}), first=("approach crafting_table",))
    counted = StepCounter(_Maps(make_env(POGOSTICK, ["fence"]), [open_map, pocket]))
    _, out = ExecutorMDP(counted, layout, agent.detector, [(start, to_table)], max_steps=5, seed=0).reset(seed=0)
    assert out["world"]["facing"] != "crafting_table" and not out["is_success"]
    assert counted.counts.steps == 2


def test_an_executor_learned_for_one_grounding_is_trained_on_it_alone(planner):
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    assert _sibling_tasks(agent, ("tree", "air"))[3] == []  # approach air: no such action, scoped



class _Captured(Exception):
    pass


def test_a_refinement_trains_on_where_the_executor_failed_and_on_what_it_learned_from(planner):
    """An executor learned in this novelty that fails from a new state is refined on its old
    tasks and on that state. 893e059 dropped the new one: each refinement trained on the old
    tasks alone, and the start it had failed from was never practised (the wide saplings, seed
    4: refined in a confirming episode, then 3 of 100 evaluation maps failed)."""
    from kb_agent.agent import LearningBudget

    agent = Agent.from_domain(POGOSTICK, method="rapid_dqn", planner=planner,
                              budget=LearningBudget(total_steps=300, action_models=False))
    op = _write_back_after(agent, ("crafting_table", "tree"))
    kb, layout = agent.kb, Layout(agent.kb)
    info = make_env(POGOSTICK).reset(seed=0)[1]
    old_start = StartState.from_info({**info, "facing": "crafting_table"})
    at_table = facing(agent.detector.state(info), "crafting_table")
    old = (old_start, layout.goal(at_table, kb.apply("approach", ("crafting_table", "tree"), at_table)))
    agent.store.tasks[op.name] = [old]
    here = {**info, "facing": "air"}
    before = agent.detector.state(here)
    failure = check(kb, "approach", ("air", "tree"), before, before, any_effect=False, reason="")
    failure = replace(failure, operator=op.name)
    seen = []

    def train(label, attempt, layout, tasks, env, previous, transfer, weights, stop=None, refine=False, **_):
        seen.append((tasks, refine))
        raise _Captured

    agent.trainer.train = train
    try:
        agent.recovery.recover("fire", failure, (here, here, here), make_env(POGOSTICK))
    except _Captured:
        pass
    (tasks, refine), = seen
    assert refine
    starts = [start.facing for start, _ in tasks]
    assert starts[0] == "crafting_table" and "air" in starts  # the old task kept, the new failure added
    assert len({(s.key(), g.vector().tobytes()) for s, g in tasks}) == len(tasks)


def test_an_executor_leaves_what_the_rest_of_the_plan_needs(planner):
    """The reserve is what the failed step and the KB's plan after it need, by the KB's own
    model; an env action that, by the KB, takes a kept amount below it is held back, in the
    MDP the executor learns in and where it runs, and nothing else is."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    kb, inv = agent.kb, lambda item: FluentRef("inventory", (item,))
    info = make_env(POGOSTICK).reset(seed=0)[1]
    agent.meet(info)
    held = {inv("plank"): 2, inv("stick"): 4, inv("tree_tap"): 1, inv("tree_log"): 3, FluentRef("world", ("tree",)): 1}
    before = facing(agent.detector.state(info), "air").with_changes(values=held)
    failure = check(kb, "approach", ("air", "tree"), before, before, any_effect=False, reason="")
    reserve = agent.recovery.practice.reserve(failure, before)
    kept = dict(reserve.keep)
    # the pogo stick's planks and sticks, the tap for its rubber, the tree the tap and the
    # approach need, the table it is crafted at
    assert kept == {inv("plank"): 2, inv("stick"): 4, inv("tree_tap"): 1, FluentRef("world", ("tree",)): 1,
                    FluentRef("world", ("crafting_table",)): 1}
    assert Reserve.parse(reserve.text()) == reserve

    hold = agent.store.holding(reserve, {"approach"})
    at_table = facing(before, "crafting_table")
    assert "craft_stick" in hold(at_table)  # 2 planks -> 0, the pogo stick's
    assert "craft_plank" not in hold(at_table)  # logs are not kept: nothing after needs them
    assert "break" in hold(facing(before, "tree"))  # the last tree, which the tap needs
    assert hold(at_table.with_changes(values={inv("plank"): 6})) == {"craft_tree_tap"}  # planks 6 -> 4 kept; a stick not
    assert agent.store.holding(Reserve(), {"approach"}) is None

    layout = Layout(kb)
    start = StartState.from_info({**info, "facing": "crafting_table",
                                  "inventory": {**info["inventory"], "plank": 2, "stick": 4, "tree_tap": 1}})
    goal = layout.goal(before, kb.apply("approach", ("air", "tree"), before))
    mdp = ExecutorMDP(make_env(POGOSTICK), layout, agent.detector, [(start, goal)], max_steps=5, seed=0, hold=hold)
    _, out = mdp.reset(seed=0)
    assert out["world"]["facing"] == "crafting_table" and out["world"]["inventory"]["plank"] == 2
    assert not out["action_mask"][layout.action_index["craft_stick"]]
    free = ExecutorMDP(make_env(POGOSTICK), layout, agent.detector, [(start, goal)], max_steps=5, seed=0)
    assert free.reset(seed=0)[1]["action_mask"][layout.action_index["craft_stick"]]


def test_an_executor_run_in_a_plan_keeps_what_the_plans_rest_needs(planner):
    """Run as a step of a plan, an executor also holds back the env actions after which, by
    the KB, the plan's rest no longer applies from where the step leaves it: the planks the
    pogo stick needs, which no reserve kept where there were none. Planks to spare are free,
    and a plan already broken keeps nothing; with no rest, nothing is kept."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    inv = lambda item: FluentRef("inventory", (item,))  # noqa: E731
    info = make_env(POGOSTICK).reset(seed=0)[1]
    agent.meet(info)
    state = facing(agent.detector.state(info), "air").with_changes(
        values={inv("plank"): 2, inv("stick"): 4, inv("rubber"): 1})
    hold = agent.store.keeping("approach", ("air", "crafting_table"), [("craft_pogo_stick", ())])
    assert "craft_stick" in hold(state)  # 2 planks -> 0: the pogo stick's
    assert "craft_stick" not in hold(state.with_changes(values={inv("plank"): 4}))
    assert hold(state.with_changes(values={inv("rubber"): 0})) == set()  # no rubber: the rest fails anyway
    assert agent.store.keeping("approach", ("air", "crafting_table"), []) is None


def test_the_failed_task_is_also_posed_as_the_kbs_plan_reaches_it(planner):
    """Besides the failure's state set up on new maps, RL practises it as the task reaches it:
    on each new map, the plan's steps from the episode's start up to the failed one, each
    carried out by its executor; where they lead elsewhere, the reset options set it up."""
    agent = Agent.from_domain(POGOSTICK, planner=planner)
    kb = agent.kb
    env = make_env(POGOSTICK)
    info = env.reset(seed=0)[1]
    agent.meet(info)
    plan = planner.solve(kb, init=agent.detector.state(info))
    assert plan.solved
    k = next(i for i, step in enumerate(plan.plan) if step.operator == "craft_plank")
    assert k >= 2
    for step in plan.plan[:k]:
        for action in agent.store.get(step.operator).actions(step.args):
            _, _, _, _, at = env.step(info["action_names"].index(action))
    before = agent.detector.state(at)
    failure = check(kb, "craft_plank", (), before, before, any_effect=False, reason="")
    layout = Layout(kb)
    start, goal = StartState.from_info(at), layout.goal(before, kb.apply("craft_plank", (), before))
    (task, same), = agent.recovery.practice.as_reached(failure, start, goal, plan.plan)
    assert same is goal and replace(task, prefix=()) == start
    assert task.prefix == tuple((step.operator, tuple(step.args)) for step in plan.plan[:k])
    from_here = planner.solve(kb, init=before).plan
    assert agent.recovery.practice.as_reached(failure, start, goal, from_here) == []  # the failed step comes first

    world = make_env(POGOSTICK)
    mdp = ExecutorMDP(world, layout, agent.detector, [(task, goal)], max_steps=5, seed=1, reach=agent.recovery.practice.reach)
    for seed in range(3):
        _, out = mdp.reset(seed=seed)
        assert replace(StartState.from_info(out["world"]), prefix=task.prefix) == task
        assert world.unwrapped.steps == len(task.prefix)  # reached by the plan's steps, each an env step
    elsewhere = replace(task, inventory={**task.inventory, "stick": 3})  # the plan's steps give no sticks
    mdp = ExecutorMDP(world, layout, agent.detector, [(elsewhere, goal)], max_steps=5, seed=1,
                      reach=agent.recovery.practice.reach)
    _, out = mdp.reset(seed=0)
    assert out["world"]["inventory"]["stick"] == 3 and world.unwrapped.steps == 0
