"""The agent: plan, execute operator by operator, monitor, diagnose, learn, write back, replan.

>>> agent = Agent.from_domain("domains/pogostick", method="rapid_her_tl")   # doctest: +SKIP
>>> result = agent.run_episode(make_env("domains/pogostick", ["axe_to_break"]), seed=0)
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any


from kb_agent.agent.detector import Detector
from kb_agent.agent.diagnosis import Diagnosis, diagnose, entity_type
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import LearnedExecutor, Session, run_policy, scripted_executors
from kb_agent.agent.mdp import ExecutorMDP, StartState
from kb_agent.agent.methods import LearningBudget, get_method, make_learner
from kb_agent.agent.monitor import Failure, FailureKind, check
from kb_agent.agent.recovery import collect_evidence, exploration_weights, fits, gain, task_goal
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.spec import AgentSpec, load_agent_spec
from kb_agent.agent.writeback import Evidence, learn_operator, learned_name, root_operator
from kb_agent.errors import KBAgentError
from kb_agent.kb import Atom, Entity, KnowledgeBase, Operator, SlotsFull, State
from kb_agent.kb.formulas import walk
from kb_agent.pddl import format_operator, read_dir
from kb_agent.planning import Planner, PlanResult


@dataclass
class EpisodeResult:
    success: bool
    steps: int
    plans: int = 0
    failures: list[Failure] = field(default_factory=list)
    learned: list[str] = field(default_factory=list)
    events: list[str] = field(default_factory=list)


@dataclass
class LearningRecord:
    """One recovery attempt: what failed, what was learned, at what cost."""

    label: str
    failed_operator: str
    diagnosis: Diagnosis
    steps: int
    episodes: int
    reached: bool
    wall_time: float
    success_curve: list[tuple[int, float]]
    operator: str | None = None  # the written-back operator, when learning reached the threshold
    evaluation: float = 0.0  # greedy success rate of the executor after learning


class Agent:
    """A knowledge-based agent over one KnowledgeBase (see the module docstring)."""

    def __init__(self, kb: KnowledgeBase, spec: AgentSpec, method: str = "rapid_her_tl",
                 budget: LearningBudget | None = None, planner: Planner | None = None, seed: int = 0,
                 reporter: QuietReporter | None = None, max_steps: int = 400):
        self.kb, self.spec, self.method = kb, spec, get_method(method)
        self.budget = budget or LearningBudget()
        self.planner = planner or Planner(timeout=10.0)
        self.seed, self.max_steps = seed, max_steps
        self.reporter = reporter or QuietReporter()
        self.detector = Detector(kb, spec.detector)
        self.executors: dict[str, Any] = scripted_executors(kb, spec.executors)
        self.evidence: dict[str, Evidence] = {}  # successful runs of each learned executor
        self.tasks: dict[str, list] = {}  # (start, goal) pairs each learned executor trains on
        self.records: list[LearningRecord] = []
        self.last_learner = None
        self.task_executor = None  # the "her" method's one learner for the whole task
        self._task_label: str | None = None  # the novelty it last learned for
        self.label = "initial"
        if not any(kb.slots.capacity.values()):
            p = spec.placeholders
            kb.slots.capacity.update(entity=p.entities, action=p.actions, goal=p.goals)

    @classmethod
    def from_domain(cls, domain_dir: str | Path, **kwargs) -> Agent:
        """An agent over a domain folder: its PDDL, its agent.yaml, and any saved executors."""
        agent = cls(read_dir(domain_dir), load_agent_spec(domain_dir), **kwargs)
        agent.load_executors(Path(domain_dir))
        return agent

    # --- the loop --------------------------------------------------------------------

    def run_episode(self, env, seed: int | None = None, learn: bool = True) -> EpisodeResult:
        """One task episode: plan, act, and (when ``learn``) recover from failures."""
        session = Session(env, self.detector, max_steps=self.max_steps)
        session.reset(seed=seed)
        self.meet(session.info)
        if not self.method.planning:
            return self._run_policy_episode(session, env, learn)
        result = EpisodeResult(False, 0)
        for _ in range(12):  # replans per episode
            if session.info["is_success"] or session.done:
                break
            plan = self.plan(session.state)
            result.plans += 1
            if not plan.solved:
                if self._adopt_unknowns(session.info):
                    continue
                result.events.append(f"planning {plan.status.value}: {plan.message}")
                self.reporter.emit("event", result.events[-1])
                break
            self.reporter.emit("plan", plan)
            failure, start_info = self.execute(session, plan)
            if failure is None:
                continue
            result.failures.append(failure)
            if not failure.blocking:
                self.reporter.emit("event", f"unexpected effect of {failure.operator}: {', '.join(failure.unexpected)}")
                continue
            if not learn or not self.recover(failure, start_info, session.info, env):
                break
            result.learned.append(self.records[-1].operator)
        result.success, result.steps = bool(session.info["is_success"]), session.steps
        return result

    def meet(self, info: dict[str, Any]) -> None:
        """At first contact, the env's actions are the known primitive actions."""
        if not self.kb.actions:
            for action in info["action_names"]:
                self.kb.add_action(action, "initial")

    def plan(self, state: State) -> PlanResult:
        """A plan from ``state`` to the task goal (cached: an unchanged KB costs no JVM)."""
        self.kb.set_task(replace(self.kb.task, init=state))
        return self.planner.solve(self.kb)

    def _adopt_unknowns(self, info: dict[str, Any], actions: bool = False) -> bool:
        """Give unknown entities (and, if asked, actions) KB names and slots, e.g. when no plan
        exists because the agent faces an entity the KB cannot name; True if any were added."""
        unknowns = self.detector.unknowns(info)
        if not unknowns.entities and not (actions and unknowns.actions):
            return False
        provenance = f"novelty:{self.label}"
        try:
            for name in sorted(unknowns.entities):
                self.kb.add_entity(Entity(name, entity_type(self.kb, self.detector), True, provenance))
                self.kb.fill_placeholder("entity", name, provenance)
            for name in sorted(unknowns.actions) if actions else ():
                self.kb.add_action(name, provenance)
                self.kb.fill_placeholder("action", name, provenance)
        except SlotsFull as err:  # the KB can name it, but no network will see it
            self.reporter.emit("warning", str(err))
        return True

    def execute(self, session: Session, plan: PlanResult) -> tuple[Failure | None, dict]:
        """Run the plan's operators in turn; the first failure and the info it started from."""
        for step in plan.plan:
            executor = self.executors.get(step.operator)
            if executor is None:
                raise KBAgentError(f"operator {step.operator!r} has no executor: add it to agent.yaml's executors")
            start_info, before = session.info, session.state
            if not executor.can_start(step.args, before):
                return None, start_info  # the state is not what the plan assumed: replan
            first = len(session.transitions)
            outcome = executor.run(session, step.args)
            taken = session.transitions[first:]
            failure = self._monitor(step.operator, step.args, before, session, outcome, taken)
            if failure is not None:
                return failure, start_info
            if session.done:
                break
        return None, session.info

    def _monitor(self, name: str, args, before: State, session: Session, outcome, taken) -> Failure | None:
        observed = session.state
        any_effect = any(t.effect for t in taken)
        reason = session.info.get("reason", "")
        if name in self.evidence:  # learned: success is reaching the goal; side effects refine the model
            if outcome.completed:
                self._refine(name, args, before, observed)
                return None
            root = self.executors[name].goal_operator
            failure = check(self.kb, root, args, before, observed, any_effect, reason)
            if failure is None:  # the root's effects all hold, yet the executor's goal was not met
                return Failure(FailureKind.MISSING_EFFECT, name, tuple(args), before, observed, observed,
                               reason=reason)
            # an executor that stopped short failed, even where the world changed more than expected
            kind = FailureKind.MISSING_EFFECT if failure.kind is FailureKind.UNEXPECTED_EFFECT else failure.kind
            return replace(failure, kind=kind, operator=name)
        return check(self.kb, name, args, before, observed, any_effect, reason)

    def _refine(self, name: str, args, before: State, observed: State) -> None:
        self.evidence[name].add(before, observed)
        self._remodel(name, args)

    def _remodel(self, name: str, args, **meta: str) -> Operator:
        """Learn a learned operator's model again from all its evidence, keeping its meta."""
        op = self.kb.operators[name]
        superseded = self.kb.operators[dict(op.meta)["supersedes"]]
        new = learn_operator(self.kb, superseded, args, self.evidence[name], name, op.provenance)
        new = new.with_meta(**{**{k: v for k, v in op.meta if k != "support"}, **meta})
        if new != op:
            self.kb.replace_operator(name, new)
        return new

    # --- recovery: diagnose, learn, write back -------------------------------------

    def recover(self, failure: Failure, start_info: dict, info: dict, env) -> bool:
        """Learn an executor for a failed operator and write it back; False (KB unchanged)
        when learning does not reach the threshold within the budget.

        A learned operator that fails in the novelty it was learned for is *refined*: its
        executor trains on, from all the states it failed from. One that fails in a later
        novelty gets a new executor (starting from the last one's weights with transfer)."""
        snapshot = self.kb.snapshot()
        diagnosis = diagnose(self.kb, self.detector, failure, info, self.label)
        self.reporter.emit("diagnosis", diagnosis)
        name = failure.operator
        refine = name in self.evidence and self.kb.operators[name].provenance == f"learned:{self.label}"
        layout = Layout(self.kb)
        root = root_operator(self.kb, name)
        before = self.detector.state(start_info)
        goal = layout.goal(before, self.kb.apply(root, failure.args, before))
        if not (goal.at_least.any() or goal.at_most.any()):
            self.reporter.emit("warning", f"{name}: its effects give no learnable goal")
            self.kb.restore(snapshot)
            return False
        tasks = (self.tasks[name] if refine else []) + [(StartState.from_info(start_info), goal)]
        previous = self.executors[name].learner if refine else self.last_learner
        learner, result, mdp = self._learn(layout, tasks, env, previous, transfer=refine or self.method.transfer,
                                           focus=self._focus(failure))
        record = LearningRecord(self.label, name, diagnosis, result.steps, result.episodes,
                                result.reached, result.wall_time, result.success_curve)
        self.records.append(record)
        evidence, record.evaluation = self._evaluate(learner, mdp, record) if result.reached else (Evidence(), 0.0)
        if not evidence.runs:
            self.kb.restore(snapshot)
            self.reporter.emit("warning", f"learning for {name} used {result.steps} of its "
                               f"{self.budget.total_steps} steps without reaching {self.budget.success_threshold}: "
                               "the KB is left as it was")
            return False
        if refine:
            self._refine_executor(name, failure.args, learner, evidence, tasks, record)
        else:
            self._write_back(failure, root, learner, evidence, tasks, record)
        return True

    def _evaluate(self, learner, mdp: ExecutorMDP, record: LearningRecord) -> tuple[Evidence, float]:
        """Greedy evaluation of a learner that reached the threshold while exploring; while it
        falls short greedily and budget is left, it trains on with exploration at its floor."""
        evidence, rate = collect_evidence(learner, mdp, episodes=30, seed=self.seed)
        while rate < self.budget.success_threshold and record.steps < self.budget.total_steps:
            floor = learner.config.exploration_final_eps
            learner.config = replace(learner.config, total_steps=self.budget.total_steps - record.steps,
                                     exploration_initial_eps=floor)
            more = learner.learn(mdp, callback=self.reporter.learning(self.label, learner.config.total_steps),
                                 exploration_weights=learner.exploration_weights)
            self.reporter.close_learning()
            record.steps += more.steps
            record.episodes += more.episodes
            record.wall_time += more.wall_time
            record.success_curve += [(record.steps - more.steps + s, v) for s, v in more.success_curve]
            evidence, rate = collect_evidence(learner, mdp, episodes=30, seed=self.seed)
        return evidence, rate

    def _used_actions(self) -> set[str]:
        """Env actions the KB's operators are carried out with (templates filled every way)."""
        used = set()
        for executor in self.executors.values():
            for template in getattr(executor, "template", ()):
                used |= {a for a in self.kb.actions if fits(template, a)}
        return used

    def _focus(self, failure: Failure) -> set[str]:
        """The failed operator's own actions and those acting on the entities whose facts
        (predicates, not counts) it tests, e.g. ``approach crafting_table``."""
        executor = self.executors.get(failure.operator)
        focus = set(executor.actions(failure.args)) if hasattr(executor, "actions") else set()
        op = self.kb.operators[failure.operator]
        entities = {a for node in walk(op.precondition.bind(op.binding(failure.args)))
                    if isinstance(node, Atom) for a in node.args if a in self.kb.entities}
        return focus | {a for a in self.kb.actions if set(a.split()[1:]) & entities}

    def _learn(self, layout: Layout, tasks, env, previous, transfer: bool, focus: set[str] = frozenset()):
        seed = self.seed + len(self.records)
        mdp = ExecutorMDP(copy.deepcopy(env), layout, self.detector, tasks,
                          max_steps=self.budget.episode_steps, seed=seed, return_share=self.budget.return_share)
        learner = make_learner(self.method, self.budget, layout.obs_dim, layout.goal_dim, layout.n_actions,
                               seed=seed, previous=previous if transfer else None)
        callback = self.reporter.learning(self.label, self.budget.total_steps)
        weights = exploration_weights(layout, self.kb, self.budget.exploration_boost, focus, self._used_actions())
        try:
            result = learner.learn(mdp, callback=callback, exploration_weights=weights)
        finally:
            self.reporter.close_learning()
        return learner, result, mdp

    def _refine_executor(self, name: str, args: tuple[str, ...], learner, evidence: Evidence, tasks,
                         record: LearningRecord) -> None:
        executor = self.executors[name]
        executor.learner = learner
        self.tasks[name] = tasks
        for start, end in evidence.runs:
            self.evidence[name].add(start, end)
        new = self._remodel(name, args, success_rate=f"{record.evaluation:.2f}")
        self.last_learner = learner
        record.operator = name
        self.reporter.emit("learned", format_operator(new))

    def _write_back(self, failure: Failure, root: str, learner, evidence: Evidence, tasks,
                    record: LearningRecord) -> None:
        provenance = f"learned:{self.label}"
        name = learned_name(self.kb, failure.operator, gain(self.kb, root, failure, self.detector))
        op = learn_operator(self.kb, self.kb.operators[failure.operator], failure.args, evidence, name, provenance)
        op = op.with_meta(success_rate=f"{record.evaluation:.2f}", learn_steps=record.steps)
        self.kb.add_operator(op)
        self.kb.disable_operator(failure.operator, provenance)
        self.executors[name] = LearnedExecutor(self.kb, name, learner, root, self.budget.episode_steps)
        self.evidence[name] = evidence
        self.tasks[name] = tasks
        self.last_learner = learner
        record.operator = name
        self.reporter.emit("learned", format_operator(self.kb.operators[name]))

    # --- the "her" baseline: one policy for the whole task ------------------------

    def _run_policy_episode(self, session: Session, env, learn: bool) -> EpisodeResult:
        self._adopt_unknowns(session.info, actions=True)  # what the policy sees needs slots too
        layout = Layout(self.kb)
        goal = task_goal(layout, self.kb, session.state)
        if learn and self._task_label != self.label:  # a new novelty: adapt the one policy to it
            self._task_label = self.label
            learner, result, _ = self._learn(layout, [(None, goal)], env, self.last_learner, self.method.transfer)
            self.records.append(LearningRecord(self.label, "task", None, result.steps, result.episodes,
                                               result.reached, result.wall_time, result.success_curve))
            self.task_executor = learner
            self.last_learner = learner
        if self.task_executor is not None:
            run_policy(session, self.task_executor, layout, goal, self.max_steps)
        return EpisodeResult(bool(session.info["is_success"]), session.steps)

    # --- saving and loading executors ---------------------------------------------

    def save_executors(self, directory: Path) -> None:
        """Checkpoints of the learned executors next to a written domain; meta says where."""
        (directory / "executors").mkdir(parents=True, exist_ok=True)
        for name, executor in self.executors.items():
            if isinstance(executor, LearnedExecutor):
                executor.learner.save(directory / "executors" / f"{name}.pt")
                self.evidence[name].save(directory / "executors" / f"{name}.evidence.json")
                self.kb.operators[name] = self.kb.operators[name].with_meta(executor=f"executors/{name}.pt")

    def load_executors(self, directory: Path) -> None:
        from kb_agent.learning.checkpoint import load_learner

        for name, op in self.kb.operators.items():
            meta = dict(op.meta)
            if "executor" not in meta or not op.enabled:
                continue
            learner = load_learner(directory / meta["executor"])
            root = root_operator(self.kb, name)
            self.executors[name] = LearnedExecutor(self.kb, name, learner, root, self.budget.episode_steps)
            self.evidence[name] = Evidence.load(directory / "executors" / f"{name}.evidence.json")
