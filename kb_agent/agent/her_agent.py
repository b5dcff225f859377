"""The paper's pure-HER baseline: one goal-conditioned policy for the whole task, no planner.

It shares the agent's episode start (first contact, slots for what is new) and its trainer;
at each new novelty it adapts its one policy to the task (with transfer: from where it was).
"""

from __future__ import annotations

from kb_agent.agent.agent import Agent, EpisodeResult
from kb_agent.agent.encoding import Goal, Layout
from kb_agent.agent.executors import run_policy
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.rl import exploration_weights
from kb_agent.errors import KBAgentError
from kb_agent.kb import Atom, Compare, FluentRef, KnowledgeBase, Num, State, conjuncts
from kb_agent.learning import Learner


class HERAgent(Agent):
    """Learns the whole task with HER and acts with that policy (the ``her`` method)."""

    plans = False

    def __init__(self, *args, method: str = "her", **kwargs):
        super().__init__(*args, method=method, **kwargs)
        self.task_executor: Learner | None = None
        self._task_label: str | None = None  # the novelty it last learned for

    def run_episode(self, env, seed: int | None = None, learn: bool = True, surprises: bool = True) -> EpisodeResult:
        session = self.start(env, seed)
        self.adopt_unknowns(session.info, actions=True)  # what the policy sees needs slots too
        layout = Layout(self.kb)
        goal = task_goal(layout, self.kb, session.state)
        if learn and self._task_label != self.label:  # a new novelty: adapt the one policy to it
            self._task_label = self.label
            weights = exploration_weights(layout, self.kb, self.budget.exploration_boost)
            learner, result, _ = self.trainer.train(self.label, len(self.records), layout, [(None, goal)], env,
                                                    self.store.last_learner, self.method.transfer, weights)
            self.records.append(LearningRecord(self.label, "task", None, result.steps, result.episodes,
                                               result.reached, result.wall_time, result.success_curve))
            self.task_executor = self.store.last_learner = learner
        if self.task_executor is not None:
            run_policy(session, self.task_executor, layout, goal, self.max_steps)
        return EpisodeResult(bool(session.info["is_success"]), session.steps)


def task_goal(layout: Layout, kb: KnowledgeBase, state: State) -> Goal:
    """The task goal (a conjunction of atoms and comparisons with numbers) as a slot goal."""
    atoms, values = set(state.atoms), dict(state.values)
    for part in conjuncts(kb.task.goal):
        if isinstance(part, Atom):
            atoms.add(part)
        elif isinstance(part, Compare) and isinstance(part.left, FluentRef) and isinstance(part.right, Num):
            values[part.left] = part.right.value + (1 if part.op == ">" else 0)
        else:
            raise KBAgentError(f"the her baseline supports goals of atoms and (>= (f ..) n), not {part}")
    return layout.goal(state, State(frozenset(atoms), values))
