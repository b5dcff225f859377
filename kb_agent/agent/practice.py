"""What RL practises for a failure, and what it must leave: the tasks an executor trains on.

An executor learned from the one state its operator failed from is then used from every
state the KB's plans bring it to. :class:`Practice` poses, besides that state (a new map
drawn round what it faced, as the paper's failure start states):

- the failed task **as the task reaches it** (:meth:`Practice.as_reached`): on new maps,
  the KB's plan from where the episode began up to the failed step, each step carried out
  by its executor (:meth:`Practice.reach`), so the executor meets the places the plans' own
  paths lead to;
- for an executor that is one env action naming a parameter (``approach {to}``), every other
  **grounding** it stands for (:meth:`Practice.siblings`), from where it failed and from where
  the KB's plan takes each;
- the **reserve** (:meth:`Practice.reserve`): what the executor must leave for the rest of
  the plan, which the policy may then not spend.
"""

from __future__ import annotations

from dataclasses import replace

from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.detector import Detector
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import Reserve, lifted_template
from kb_agent.agent.session import Session
from kb_agent.agent.mdp import StartState, task_key
from kb_agent.agent.monitor import Failure, FailureKind
from kb_agent.agent.store import ExecutorStore
from kb_agent.agent.writeback import failure_scope
from kb_agent.kb import KnowledgeBase, State
from kb_agent.planning import Planner



class Practice:
    """The tasks and the reserve of an executor learned for a failure (see the module docstring)."""

    def __init__(self, kb: KnowledgeBase, detector: Detector, store: ExecutorStore, planner: Planner):
        self.kb, self.detector, self.store, self.planner = kb, detector, store, planner

    def tasks(self, layout: Layout, failure: Failure, start: StartState, goal, before: State,
              infos: tuple[dict, dict, dict]) -> list:
        """The (start, goal) tasks for ``failure``: the failed one from ``start`` first, then
        as the task reaches it, then its siblings. ``infos``: the env's info where the episode
        began, where the operator began, and now."""
        plan = self.planner.solve(self.kb, init=self.detector.state(infos[0]))  # the KB's, from the episode's start
        plan = plan.plan if plan.solved else []
        return [(start, goal)] + self.as_reached(failure, start, goal, plan) + \
            self.siblings(layout, failure, start, goal, before, infos, plan)

    def reserve(self, failure: Failure, before: State) -> Reserve:
        """What the executor must leave for the plan: for each fluent, the least amount at
        ``before`` from which the failed step and the KB's plan after it still apply, by the
        KB's own model (with less, that plan breaks: an item the plan still needs spent by
        the executor on the way). Nothing where no plan follows."""
        step = (failure.operator, tuple(failure.args))
        plan = self.planner.solve(self.kb, init=self.kb.apply(*step, before))
        if not plan.solved:
            return Reserve()
        steps = [step] + [(s.operator, tuple(s.args)) for s in plan.plan]
        keep = []
        for ref, value in sorted(before.values.items(), key=str):
            if not value or value != int(value):
                continue
            least = next((m for m in range(int(value) + 1)
                          if self.kb.simulate(steps, before.with_changes(values={ref: m}))[1] is None), 0)
            if least:
                keep.append((ref, float(least)))
        return Reserve(tuple(keep))

    def as_reached(self, failure: Failure, start: StartState, goal, plan: list) -> list:
        """The failed task as the task reaches it: on new maps, the steps of the KB's plan from
        where the episode began up to the failed one, each carried out by its executor
        (:meth:`reach`). A map drawn round a faced entity seldom has what the plans' own paths
        lead to (the case: docs/decisions/evidence.md). ``plan``: the KB's plan from where the
        episode began."""
        steps: list[tuple[str, tuple[str, ...]]] = []
        for step in plan:
            if step.operator == failure.operator and tuple(step.args) == tuple(failure.args):
                return [(replace(start, prefix=tuple(steps)), goal)] if steps else []
            if self.store.get(step.operator) is None:
                return []
            steps.append((step.operator, tuple(step.args)))
        return []

    def reach(self, world, prefix: tuple, seed: int):
        """``world`` reset to a new map and ``prefix``'s steps carried out there by their
        executors, as a task episode would; (obs, info), or None where one fell short."""
        session = Session(world, self.detector, max_steps=DEFAULTS.prefix_steps)
        session.reset(seed=seed)
        for operator, args in prefix:
            executor = self.store.get(operator)
            if executor is None or not executor.run(session, args).completed or session.done:
                return None
        return session.obs, session.info

    def siblings(self, layout: Layout, failure: Failure, start: StartState, failed_goal, before: State,
                 infos: tuple[dict, dict, dict], plan: list) -> list:
        """More (start, goal) tasks where the failed operator's executor is one env action
        naming a parameter (``approach {to}``): what RL learns for it stands for every
        grounding, so it is trained on each, not on the failed one alone. They are the
        operator's other groundings from where it failed, and every step of it in the KB's
        plan from where the episode began, from the state the plan reaches there. Each begins
        where the written-back executor's first try (the refused template, grounded) falls
        short, as where its policy is used: that try was never seen to fail for these
        groundings, and on most maps it works, so the maps where it does not are the ones to
        train on. The cases: docs/decisions/evidence.md."""
        executor, op = self.store.get(failure.operator), self.kb.operators[failure.operator]
        if lifted_template(executor) is None:
            return []
        if failure_scope(op, failure.args, executor.actions(failure.args), set(self.kb.actions)):
            return []  # what it learns stands for the failed grounding only (one the world lacks)
        steps = [(before, args) for action in sorted(self.kb.actions)
                 for name, args in self.store.carried_out_by(self.kb, action, before)
                 if name == failure.operator and args != failure.args]
        like = {**infos[2], "states": {k: v for info in infos for k, v in (info.get("states") or {}).items()}}
        state = self.detector.state(infos[0])
        for step in plan:
            if step.operator == failure.operator:
                steps.append((state, step.args))
            state = self.kb.apply(step.operator, step.args, state)
        tasks, posed = [], {task_key((start, failed_goal))}
        # refused, its grounding is tried before the policy where it is written back (Recovery._write_back)
        first = failure.kind is FailureKind.PRECONDITION
        for state, args in steps:
            if not self.kb.applicable(failure.operator, args, state):
                continue
            goal = layout.goal(state, self.kb.apply(failure.operator, args, state))
            task = StartState.from_info(self.detector.info(state, like)) if state != before else start
            if (goal.at_least.any() or goal.at_most.any()) and (key := task_key((task, goal))) not in posed:
                posed.add(key)
                tasks.append((replace(task, first=tuple(executor.actions(args)) if first else ()), goal))
        return tasks
