"""The agent: plan, execute operator by operator, monitor, diagnose, learn, write back, replan.

>>> agent = Agent.from_domain("domains/pogostick", method="rapid_her_tl")   # doctest: +SKIP
>>> result = agent.run_episode(make_env("domains/pogostick", ["axe_to_break"]), seed=0)
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any


from kb_agent.agent.action_models import TransitionLog, learn_rules, operator_name
from kb_agent.agent.detector import Detector
from kb_agent.agent.diagnosis import Diagnosis, diagnose, entity_type
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import LearnedExecutor, ScriptedExecutor, Session, run_policy, scripted_executors
from kb_agent.agent.mdp import ExecutorMDP, StartState
from kb_agent.agent.methods import LearningBudget, get_method, make_learner
from kb_agent.agent.monitor import Failure, FailureKind, check
from kb_agent.agent.recovery import collect_evidence, exploration_weights, fits, gain, groundings, task_goal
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
    operator: str | None = None  # the written-back operator(s), when the gap was closed
    evaluation: float = 0.0  # greedy success rate of the executor after learning
    closed_by: str = "rl"  # "rl": a learned executor; "models": the planner with observed action models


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
        self.models = TransitionLog()  # every transition seen, for action models
        self.last_learner = None
        self.task_executor = None  # the "her" method's one learner for the whole task
        self._task_label: str | None = None  # the novelty it last learned for
        self.label = "initial"
        self._episode_start: dict[str, Any] = {}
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
        session = Session(env, self.detector, max_steps=self.max_steps,
                          log=self.models if self.budget.action_models else None)
        session.reset(seed=seed)
        self.meet(session.info)
        self._episode_start = session.info  # a gap closed by models must be closed from here too
        self.models.start_era(self.label)
        self._tell_words()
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
        self._tell_words()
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
        self._tell_words()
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
        # in the KB's new terms: where the episode began, where the operator began, and now
        states = list(dict.fromkeys(self.detector.state(i) for i in (self._episode_start, start_info, info)))
        started = time.perf_counter()
        if self.budget.action_models and (used := self.close_by_models(name, states)):
            self._record_models(name, diagnosis, used, 0, 0, started, [])
            return True
        tasks = (self.tasks[name] if refine else []) + [(StartState.from_info(start_info), goal)]
        previous = self.executors[name].learner if refine else self.last_learner
        check = self._model_check(name, states) if self.budget.action_models else None
        learner, result, mdp = self._learn(layout, tasks, env, previous, transfer=refine or self.method.transfer,
                                           focus=self._focus(failure), check=check)
        if check is not None and check.closed:
            self.last_learner = learner  # what it learned still seeds the next executor (TL)
            self._record_models(name, diagnosis, check.closed, result.steps, result.episodes, started,
                                result.success_curve)
            return True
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

    def _learn(self, layout: Layout, tasks, env, previous, transfer: bool, focus: set[str] = frozenset(),
               check=None):
        seed = self.seed + len(self.records)
        mdp = ExecutorMDP(copy.deepcopy(env), layout, self.detector, tasks,
                          max_steps=self.budget.episode_steps, seed=seed, return_share=self.budget.return_share,
                          log=self.models if self.budget.action_models else None)
        learner = make_learner(self.method, self.budget, layout.obs_dim, layout.goal_dim, layout.n_actions,
                               seed=seed, previous=previous if transfer else None)
        progress = self.reporter.learning(self.label, self.budget.total_steps)
        callback = progress if check is None else (lambda p: progress(p) is not False and not check(p.steps))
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

    # --- action models: the planner closes the gap with what exploration saw ------
    #
    # Every transition (plans and RL exploration alike) goes to ``self.models``. At a failure,
    # and again while an executor learns whenever the evidence shows a new kind of outcome,
    # the agent learns rules for the env's actions (kb_agent.agent.action_models) and asks the
    # planner for a plan with them from the failure states. If one exists, the gap is closed:
    # the rules the plan uses join the KB as operators, RL stops, the agent goes on.

    def _model_check(self, failed: str, states: list[State]):
        """A check for a learner's callback: plan with action models when the evidence shows
        a new kind of outcome (after 2,000 steps, then 4,000 ...), or every ``model_check_every``."""
        last, every = {"steps": 0, "classes": self.models.classes(), "gap": 2000}, self.budget.model_check_every

        def check(steps: int) -> bool:
            classes, since = self.models.classes(), steps - last["steps"]
            if not ((classes > last["classes"] and since >= last["gap"]) or since >= every):
                return False
            # each check that finds no plan waits longer for the next (up to model_check_every)
            last.update(steps=steps, classes=classes, gap=min(2 * last["gap"], every))
            check.closed = self.close_by_models(failed, states)
            return bool(check.closed)
        check.closed = []
        return check

    def _record_models(self, failed: str, diagnosis, used: list[str], steps: int, episodes: int, started: float,
                       curve) -> None:
        record = LearningRecord(self.label, failed, diagnosis, steps, episodes, True, time.perf_counter() - started,
                                curve, operator=", ".join(used), evaluation=float("nan"), closed_by="models")
        self.records.append(record)
        self.reporter.emit("event", f"the planner closed the gap of {failed} after {steps} learning steps, "
                           f"with observed action models: {record.operator}")
        for name in used:
            self.reporter.emit("learned", format_operator(self.kb.operators[name]))

    def close_by_models(self, failed: str, states: list[State]) -> list[str]:
        """Learn action models from all evidence; if the planner, with them and without the
        failed operator, reaches the goal from every state in ``states``, put the rules its
        plans use into the KB (and refine the observed operators already there) and return
        the names of the observed operators the plans use; otherwise change nothing, return []."""
        rules = learn_rules(self.models, lambda *t: self._explained(*t, failed=failed))
        trial = self.kb.snapshot()
        self._apply_models(trial, rules, failed, None)
        used: set[str] = set()
        for state in states:
            trial.set_task(replace(trial.task, init=state))
            plan = self.planner.solve(trial)
            if not plan.solved:
                return []
            used |= {step.operator for step in plan.plan if _observed(trial.operators[step.operator])}
        self._apply_models(self.kb, rules, failed, used)
        for name in sorted(used):
            self.executors[name] = ScriptedExecutor(self.kb, name, (dict(self.kb.operators[name].meta)["action"],))
        return sorted(used)

    def _apply_models(self, kb: KnowledgeBase, rules, failed: str, keep: set[str] | None) -> None:
        """Refine the observed operators of ``kb`` with ``rules`` (one whose rule is gone is
        disabled), add the other rules as new operators (only those named in ``keep``, unless
        it is None) and disable the failed operator (unless it is an observed one: those are
        refined instead). Names are given in the same order every time, so a trial KB and
        the KB agree on them."""
        provenance = f"observed:{self.label}"
        fresh = list(rules)
        for name, op in list(kb.operators.items()):
            if not (op.enabled and _observed(op)):
                continue
            same = [r for r in fresh if r.action == dict(op.meta).get("action")
                    and r.operator(name, op.provenance).effects == op.effects]
            if not same:
                kb.disable_operator(name, provenance)
                continue
            fresh.remove(same[0])
            new = same[0].operator(name, op.provenance)
            if new != op:
                kb.replace_operator(name, new)
        taken = set(kb.operators)
        for rule in fresh:
            n = 1
            while operator_name(rule.action, n) in taken:
                n += 1
            name = operator_name(rule.action, n)
            taken.add(name)
            if keep is None or name in keep:
                kb.add_operator(rule.operator(name, provenance))
        op = kb.operators.get(failed)
        if op is not None and op.enabled and not _observed(op):
            kb.disable_operator(failed, provenance)

    def _tell_words(self) -> None:
        """The transition log describes what it sees next in the KB's words as they are now."""
        self.models.set_words([*self.kb.predicates, *self.kb.entities])

    def _explained(self, action: str, before: State, after: State, failed: str = "") -> bool:
        """Whether an enabled operator of the KB (not an observed one) carried out by this one
        action predicts the transition; free parameters range over the entities in the
        state's facts (e.g. ``approach ?from ?to``: ``?from`` is what the agent faces)."""
        context = sorted({x for atom in before.atoms for x in atom.args})
        for name, executor in self.executors.items():
            op = self.kb.operators.get(name)
            if (op is None or not op.enabled or _observed(op) or name == failed
                    or not isinstance(executor, ScriptedExecutor) or len(executor.template) != 1):
                continue
            for args in groundings(op, executor.template[0], action, context):
                if self.kb.applicable(name, args, before) and self.kb.apply(name, args, before) == after:
                    return True
        return False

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
        self.models.save(directory / "transitions.json.gz")
        for name, executor in self.executors.items():
            if isinstance(executor, LearnedExecutor):
                executor.learner.save(directory / "executors" / f"{name}.pt")
                self.evidence[name].save(directory / "executors" / f"{name}.evidence.json")
                self.kb.operators[name] = self.kb.operators[name].with_meta(executor=f"executors/{name}.pt")

    def load_executors(self, directory: Path) -> None:
        from kb_agent.learning.checkpoint import load_learner

        self.models = TransitionLog.load(directory / "transitions.json.gz")
        for name, op in self.kb.operators.items():
            meta = dict(op.meta)
            if "action" in meta and op.enabled:  # an observed action model: one env action
                self.executors[name] = ScriptedExecutor(self.kb, name, (meta["action"],))
            if "executor" not in meta or not op.enabled:
                continue
            learner = load_learner(directory / meta["executor"])
            root = root_operator(self.kb, name)
            self.executors[name] = LearnedExecutor(self.kb, name, learner, root, self.budget.episode_steps)
            self.evidence[name] = Evidence.load(directory / "executors" / f"{name}.evidence.json")


def _observed(op: Operator) -> bool:
    """Whether an operator is an action model the agent learned from transitions."""
    return op.provenance.startswith("observed:")
