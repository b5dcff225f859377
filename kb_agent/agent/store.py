"""The executor store: how each operator of the KB is carried out, and what learned ones
learned from.

Scripted executors come from agent.yaml's operator -> action mapping; observed operators
(action models) are carried out by their one env action; learned operators by a trained
policy, kept with its evidence (the successful runs its operator model is learned from) and
its tasks (the start states and goals it trains on), so a later failure can refine it. On
disk, a written domain folder holds the checkpoints beside its PDDL.
"""

from __future__ import annotations

from dataclasses import replace as dc_replace
from pathlib import Path
from typing import Iterator

from kb_agent.agent.executors import Executor, LearnedExecutor, Reserve, ScriptedExecutor, scripted_executors
from kb_agent.agent.templates import entities_in, groundings, names_an_action
from kb_agent.agent.writeback import Evidence, root_operator
from kb_agent.errors import KBAgentError
from kb_agent.files import inside
from kb_agent.kb import KnowledgeBase, State
from kb_agent.learning import Learner


class ExecutorStore:
    """Executors by operator name, with the learned ones' evidence and tasks."""

    def __init__(self, kb: KnowledgeBase, mapping: dict[str, list[str]], episode_steps: int):
        unknown = sorted(set(mapping) - set(kb.operators))
        if unknown:
            raise KBAgentError(f"agent.yaml [executors]: {', '.join(unknown)} is not an operator of the domain; "
                               f"its operators are {', '.join(kb.operators)}")
        self.kb, self.episode_steps = kb, episode_steps
        self.executors: dict[str, Executor] = dict(scripted_executors(kb, mapping))
        self.evidence: dict[str, Evidence] = {}  # successful runs of each learned executor
        self.tasks: dict[str, list] = {}  # (start, goal) pairs each learned executor trains on
        self.last_learner: Learner | None = None  # what the next executor starts from, with transfer

    def get(self, name: str) -> Executor | None:
        """The executor of operator ``name``; a version kept beside its new one (meta
        ``successor``) is carried out as its new version is (the same env actions or policy)."""
        executor = self.executors.get(name)
        op = self.kb.operators.get(name)
        if executor is None and op is not None and op.meta.successor is not None:
            successor = self.get(op.meta.successor)
            executor = None if successor is None else dc_replace(successor, operator=name)
        return executor

    def learned(self, name: str) -> LearnedExecutor | None:
        """The learned executor of an operator, or None when it has another kind."""
        executor = self.executors.get(name)
        return executor if isinstance(executor, LearnedExecutor) else None

    def bind_observed(self, name: str) -> None:
        """An observed operator is carried out by the one env action it models."""
        self.executors[name] = ScriptedExecutor(self.kb, name, (self.kb.operators[name].meta.action,))

    def add_learned(self, name: str, learner: Learner, evidence: Evidence, tasks: list) -> None:
        """A learned operator's executor; what it must leave for the plan is its meta ``keep``."""
        meta, root = self.kb.operators[name].meta, root_operator(self.kb, name)
        self.executors[name] = LearnedExecutor(self.kb, name, learner, root, self.episode_steps,
                                               first=tuple(meta.first.split(", ")) if meta.first else (),
                                               hold=self._hold(name, root))
        self.evidence[name], self.tasks[name] = evidence, tasks
        self.last_learner = learner

    def retrain(self, name: str, learner: Learner, evidence: Evidence, tasks: list) -> None:
        """A learned executor trained on: its new policy, tasks, successful runs and reserve."""
        executor = self.learned(name)
        executor.learner = learner
        executor.hold = self._hold(name, executor.goal_operator)
        self.tasks[name] = tasks
        for start, end in evidence.runs:
            self.evidence[name].add(start, end)
        self.last_learner = learner

    def check_complete(self) -> None:
        """Every operator the planner may choose has an executor (else a plan could not run)."""
        # a version kept beside its successor is carried out as its successor is (:meth:`get`)
        missing = [op.name for op in self.kb.enabled_operators() if self.get(op.name) is None]
        if missing:
            raise KBAgentError(f"agent.yaml [executors]: no executor for operator(s) {', '.join(missing)}; "
                               "map each to the env actions that carry it out")

    def carried_out_by(self, kb: KnowledgeBase, action: str, state: State) -> Iterator[tuple[str, tuple[str, ...]]]:
        """The enabled operators of ``kb`` (the store's KB or a trial copy of it) that the one env
        ``action`` carries out, with their arguments: an observed operator by the action it
        models, a scripted one by its single-action template, whose free parameters range over
        the entities in the state's facts (``approach ?from ?to``: ``?from`` is what is faced)."""
        context = entities_in(state)
        for name, op in kb.operators.items():
            if op.enabled:
                yield from ((name, args) for args in self.carries_out(kb, name, action, context))

    def carries_out(self, kb: KnowledgeBase, name: str, action: str, context: list[str]) -> Iterator[tuple[str, ...]]:
        """The arguments with which the one env ``action`` carries out operator ``name`` of
        ``kb``, enabled or not (``context``: the entities its free parameters range over)."""
        op = kb.operators[name]
        if op.meta.action is not None:
            if op.meta.action == action:
                yield ()
            return
        executor = self.get(name)  # a kept version is carried out as its successor is
        if executor is not None and len(executor.template) == 1:
            yield from groundings(op, executor.template[0], action, context)

    def unavailable(self, kb: KnowledgeBase, actions: list[str]) -> set[str]:
        """The operators of ``kb`` (enabled or not) carried out by env actions of which this
        world has none of ``actions`` to match: one template entry that names no action."""
        return {name for name in kb.operators if (executor := self.get(name)) is not None
                and not all(names_an_action(t, actions) for t in executor.template)}

    def holding(self, reserve: Reserve, spare: set[str]):
        """What a policy with ``reserve`` holds back in a state: the env actions that carry out,
        by the KB, an applicable operator (not one of ``spare``, the executor's own) taking
        something kept below its amount. None when nothing is kept."""
        if not reserve:
            return None
        return lambda state: self._breaking(state, spare, reserve.broken, self.kb.universe())

    def keeping(self, name: str, args: tuple[str, ...], rest: list[tuple[str, tuple[str, ...]]]):
        """What a learned executor run as a step of a plan holds back besides its reserve: the
        env actions that carry out, by the KB, an applicable operator (not its own) after which
        the plan's ``rest`` (its steps after this one) no longer applies from where the step's
        effects leave it, where it did before. The reserve is read once, where the executor
        was learned, and keeps nothing there was none of (an item crafted on the way, spent
        by a policy that could not find what the plan needed it for); the plan it runs in says
        what it needs from here. The step's effects are applied to the state the action leaves,
        so a fact faced or held on the way that the effects do not undo counts too, not counts
        alone (the cases: docs/decisions/evidence.md). None without a rest; each state is judged once (the KB does not change
        while a policy runs)."""
        if not rest:
            return None
        kb, universe = self.kb, self.kb.universe()
        spare = {name, root_operator(kb, name)}
        step, steps = kb.operators[name], [(kb.operators[other], tuple(given)) for other, given in rest]

        def follows(state: State) -> bool:
            now = step.apply(tuple(args), state, universe)
            for op, given in steps:
                if not op.applicable(given, now, universe):
                    return False
                now = op.apply(given, now, universe)
            return True

        judged: dict[State, set[str]] = {}

        def hold(state: State) -> set[str]:
            if state not in judged:  # a rest already broken keeps nothing
                judged[state] = self._breaking(state, spare, lambda _, after: not follows(after), universe) \
                    if follows(state) else set()
            return judged[state]
        return hold

    def _breaking(self, state: State, spare: set[str], breaks, universe) -> set[str]:
        """The env actions that carry out, by the KB, an operator applicable in ``state`` (not
        one of ``spare``, the executor's own) whose outcome ``breaks(state, after)`` says breaks
        what the executor keeps: the one loop of :meth:`holding` and :meth:`keeping`."""
        return {action for action in self.kb.actions
                if any(name not in spare and (op := self.kb.operators[name]).applicable(args, state, universe)
                       and breaks(state, op.apply(args, state, universe))
                       for name, args in self.carried_out_by(self.kb, action, state))}

    def _hold(self, name: str, root: str):
        """What a learned operator's executor holds back: its meta ``keep``, its own operators spared."""
        return self.holding(Reserve.parse(self.kb.operators[name].meta.keep), {name, root})

    # --- on disk -----------------------------------------------------------------------

    def save(self, directory: Path) -> None:
        """Checkpoints and evidence of the learned executors; their operators' meta says where."""
        (directory / "executors").mkdir(parents=True, exist_ok=True)
        for name, executor in self.executors.items():
            if isinstance(executor, LearnedExecutor):
                executor.learner.save(directory / "executors" / f"{name}.pt")
                self.evidence[name].save(directory / "executors" / f"{name}.evidence.json")
                self.kb.set_operator_meta(name, executor=f"executors/{name}.pt")

    def load(self, directory: Path) -> None:
        """Executors for the observed and learned operators of a KB read from ``directory``
        (torch is imported only when one has a checkpoint: a KB of observed operators loads
        without it)."""
        for name, op in self.kb.operators.items():  # disabled ones too: a world they held in may come back
            if op.meta.action is not None:
                self.bind_observed(name)
            if op.meta.executor is None:
                continue
            from kb_agent.learning import load_learner

            learner = load_learner(inside(directory, op.meta.executor, file=str(directory / "domain.pddl")))
            evidence = Evidence.load(directory / "executors" / f"{name}.evidence.json")
            self.add_learned(name, learner, evidence, [])
