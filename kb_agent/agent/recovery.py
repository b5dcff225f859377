"""Recovery from a failed operator: diagnose, close the gap, write back.

One failure, top to bottom (:meth:`Recovery.recover`):

1. **diagnose**: what failed, what was expected and observed, what is new; unknown things
   get placeholder slots (:mod:`kb_agent.agent.diagnosis`);
2. with the ``infogain`` method, **experiment** in the episode and plan with what the
   experiments taught (:mod:`kb_agent.agent.inquiry`) until the goal is reached or their
   budget is spent;
3. otherwise **close the gap with action models** if the planner can, from every state the
   gap must be closed from (:mod:`kb_agent.agent.action_models`), or **learn an executor by
   RL** (:mod:`kb_agent.agent.rl`) on the tasks :mod:`kb_agent.agent.practice` poses, asking
   the models again on a schedule while it learns;
4. **write back** the learned executor as an operator (:mod:`kb_agent.agent.writeback`), or
   refine the one it was, or leave the KB as it was when learning fell short. It stands for
   every grounding of the failed operator, or only for the failed one's arguments where they
   name an env action the world does not have (``approach F`` for the free-space type F:
   ``learned_approach_F_1``, beside ``approach`` for the rest).
"""

from __future__ import annotations

import time

from kb_agent.agent.action_models import ModelCheck, ModelGaps, TransitionLog
from kb_agent.agent.action_models.closing import explains, observed
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.detector import Detector
from kb_agent.agent.diagnosis import Diagnosis, diagnose, diagnose_no_plan
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import Reserve
from kb_agent.agent.session import Session
from kb_agent.agent.inquiry import Inquiry
from kb_agent.agent.mdp import StartState, merge_tasks
from kb_agent.agent.methods import LearningBudget, Method
from kb_agent.agent.practice import Practice
from kb_agent.agent.monitor import Failure, FailureKind
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.rl import ExecutorTrainer, exploration_weights, focus
from kb_agent.agent.store import ExecutorStore
from kb_agent.agent.writeback import (
    Evidence, failure_scope, learn_operator, learned_name, narrowed, remodel, root_operator,
)
from kb_agent.kb import KnowledgeBase, Provenance, State
from kb_agent.learning import Learner
from kb_agent.pddl import format_operator


class Recovery:
    """Closes the gap a failed operator opened (see the module docstring)."""

    def __init__(self, kb: KnowledgeBase, detector: Detector, store: ExecutorStore, models: TransitionLog,
                 gaps: ModelGaps, trainer: ExecutorTrainer, inquiry: Inquiry, method: Method,
                 budget: LearningBudget, reporter: QuietReporter):
        self.kb, self.detector, self.store, self.models, self.gaps = kb, detector, store, models, gaps
        self.trainer, self.inquiry, self.method = trainer, inquiry, method
        self.budget, self.reporter = budget, reporter
        self.practice = Practice(kb, detector, store, gaps.planner)
        self.records: list[LearningRecord] = []
        # (novelty, operator) -> the learner of an attempt that fell short: nothing it learned is
        # lost when the next attempt goes on from it (docs/decisions/evidence.md)
        self._unfinished: dict[tuple[str, str], Learner] = {}

    def no_plan(self, label: str, session: Session, episode_start: dict) -> bool:
        """No plan exists from where the agent is: say what the planner cannot reach, then
        (``infogain``) experiment until the goal is reached (or models that plan it from where
        the episode began are adopted: :meth:`Inquiry.recover`); False when neither."""
        diagnosis = diagnose_no_plan(self.kb, self.detector, session.info, label, episode_start)
        self.models.follow(self.kb)
        self.reporter.emit("diagnosis", diagnosis)
        if not self.method.experiments:
            return False
        record = self.inquiry.recover(label, None, session, episode_start)
        if record is not None:
            record.diagnosis = diagnosis
            self._closed(record)
        return record is not None

    def revise(self, label: str, failure: Failure, transitions: list) -> bool:
        """A surprise (the world did more than the operator said) revises the models at once,
        with ``infogain``: the rules are learned again from all evidence, and the one that
        explains the surprising step (the operator's one env step, the last of
        ``transitions``) joins the KB: in the operator's place where the operator said
        something wrong (a count changed otherwise; an observed one is refined), beside it
        where the world merely did more; True if the KB changed. A one-transition effect
        change is adopted so, with no RL step."""
        step = transitions[-1] if transitions else None
        if not (self.method.experiments and self.budget.action_models) or step is None or (
                step.before, step.after) != (failure.before, failure.observed):
            return False
        started, provenance = time.perf_counter(), Provenance("observed", label)
        rules, trial = self.inquiry.models(failure.operator, provenance)
        used = {name for name, args in self.store.carried_out_by(trial, step.action, step.before)
                if observed(trial.operators[name]) and explains(trial, name, args, step.before, step.after)}
        if not used:
            return False
        # the operator goes only where it said something wrong (2 logs, not 1); where the world
        # merely did more (the used-up item deselected) it stays beside the rule
        replaced = failure.operator if _contradicted(self.kb, failure) else ""
        snapshot = self.kb.snapshot()
        adopted = self.gaps.adopt(rules, replaced, used, provenance)
        if replaced and not all(self.gaps.planner.solve(self.kb, init=state).solved
                                for state in dict.fromkeys((failure.observed, transitions[0].before))):
            # a rule from one surprise may hold a condition by coincidence (an item that happened
            # to be held when the action did more, by chance): in the operator's place it left no plan,
            # from here or from where the episode began, where the operator had one: beside it
            self.kb.restore(snapshot, keep_names=True)
            adopted = self.gaps.adopt(rules, "", used, provenance)
        self._closed(LearningRecord(label, failure.operator, None, 0, 0, True, time.perf_counter() - started, [],
                                    operators=adopted, evaluation=float("nan"), closed_by="surprise"))
        return True

    def _closed(self, record: LearningRecord) -> None:
        self.records.append(record)
        self.reporter.emit("event", f"{record.closed_by} closed the gap of {record.failed_operator}: "
                           f"{', '.join(record.operators)}")
        for name in record.operators:
            self.reporter.emit("learned", format_operator(self.kb.operators[name]))

    def recover(self, label: str, failure: Failure, infos: tuple[dict, dict, dict], env,
                session: Session | None = None, escalate: bool = False) -> bool:
        """Close the gap of ``failure`` and write it back; False (KB unchanged) when learning
        does not reach the threshold within the budget. ``infos``: the env's info where the
        episode began, where the operator began, and now. ``escalate``: the same failure came
        back after a recovery from it in this episode (a loop), so experiments and action
        models, which closed it before, are skipped for RL.

        A learned operator that fails in the novelty it was learned for is *refined* (no experiments): its
        executor trains on, from all the states it failed from. One that fails in a later
        novelty gets a new executor (starting from the last one's weights with transfer)."""
        snapshot = self.kb.snapshot()
        diagnosis = diagnose(self.kb, self.detector, failure, infos[2], label, infos[0])
        self.models.follow(self.kb)
        self.reporter.emit("diagnosis", diagnosis)
        name, start_info = failure.operator, infos[1]
        refine = name in self.store.evidence and self.kb.operators[name].provenance == Provenance("learned", label)
        layout = Layout(self.kb)
        root = root_operator(self.kb, name)
        before = self.detector.state(start_info)
        goal = layout.goal(before, self.kb.apply(root, failure.args, before))
        # in the KB's new terms: where the episode began, where the operator began, and now
        states = list(dict.fromkeys(self.detector.state(i) for i in infos))
        started = time.perf_counter()
        observed = Provenance("observed", label)
        # an executor learned in this novelty that failed from a new state is refined, not
        # experimented around: its evidence (all but a few of its test maps) outweighs one
        # episode's, and the rules an inquiry adopted in its place were read from that episode
        # (docs/decisions/evidence.md)
        if self.method.experiments and session is not None and not session.done and not escalate and not refine:
            record = self.inquiry.recover(label, failure, session, infos[0])
            if record is not None:
                record.diagnosis = diagnosis
                self._closed(record)
                return True
        if self.budget.action_models and not escalate and (used := self.gaps.close(name, states, observed)):
            self._record_models(label, name, diagnosis, used, 0, 0, started, [])
            return True
        if not (goal.at_least.any() or goal.at_most.any()):  # RL needs one; experiments and models did not
            self.reporter.emit("warning", f"{name}: its effects give no learnable goal")
            self.kb.restore(snapshot, keep_names=True)
            return False
        tasks = self.practice.tasks(layout, failure, StartState.from_info(start_info), goal, before, infos)
        if refine:  # on what it was trained on, and on where it has now failed (dropped by 893e059)
            tasks = merge_tasks(self.store.tasks[name], tasks)
        # an attempt on this failure that fell short left a learner: the next one trains on from it
        unfinished = None if refine else self._unfinished.pop((label, name), None)
        previous = self.store.learned(name).learner if refine else unfinished or self.store.last_learner
        check = (ModelCheck(self.gaps, name, states, observed, self.budget.model_check_first,
                            self.budget.model_check_every) if self.budget.action_models else None)
        weights = exploration_weights(layout, self.kb, self.budget.exploration_boost,
                                      focus(self.kb, self.store, failure))
        reserve = self.practice.reserve(failure, before)
        learner, result, mdp = self.trainer.train(label, len(self.records), layout, tasks, env, previous,
                                                  transfer=self.method.transfer, weights=weights, stop=check,
                                                  refine=refine or unfinished is not None,
                                                  hold=self.store.holding(reserve, {name, root}), reach=self.practice.reach)
        if check is not None and check.closed:
            self.store.last_learner = learner  # what it learned still seeds the next executor (TL)
            self._record_models(label, name, diagnosis, check.closed, result.steps, result.episodes, started,
                                result.success_curve)
            return True
        record = LearningRecord(label, name, diagnosis, result.steps, result.episodes,
                                result.reached, result.wall_time, result.success_curve)
        self.records.append(record)
        evidence, record.evaluation = (self.trainer.evaluate(label, learner, mdp, record) if result.reached
                                       else (Evidence(), 0.0))
        if not evidence.runs:
            self._unfinished[(label, name)] = learner
            self.kb.restore(snapshot, keep_names=True)
            self.reporter.emit("warning", f"learning for {name} used {result.steps} of its "
                               f"{self.budget.total_steps} steps without reaching {self.budget.success_threshold}: "
                               "the KB is left as it was")
            return False
        if refine:
            self.kb.set_operator_meta(name, keep=reserve.text())
            self.store.retrain(name, learner, evidence, tasks)
            new = remodel(self.kb, name, failure.args, self.store.evidence[name], Provenance("learned", label),
                          success_rate=round(record.evaluation, 2))
        else:
            new = self._write_back(label, failure, learner, evidence, tasks, record, reserve)
        record.operators = [new.name]
        self.reporter.emit("learned", format_operator(new))
        return True

    def _write_back(self, label: str, failure: Failure, learner: Learner, evidence: Evidence, tasks,
                    record: LearningRecord, reserve: Reserve = Reserve()):
        provenance, failed = Provenance("learned", label), self.kb.operators[failure.operator]
        executor = self.store.get(failure.operator)
        script = executor.actions(failure.args) if executor is not None else []
        scope = failure_scope(failed, failure.args, script, set(self.kb.actions))
        name = learned_name(self.kb, failure.operator, failure.args, failure.before,
                            self.detector.names.inventory, scope)
        op = learn_operator(self.kb, failed, failure.args, evidence, name, provenance, scope)
        op = op.with_meta(success_rate=round(record.evaluation, 2), learn_steps=record.steps, keep=reserve.text())
        if failure.kind is FailureKind.PRECONDITION and not scope and executor is not None and executor.template:
            op = op.with_meta(first=", ".join(executor.template))  # refused, so trying it first costs a step
        self.kb.add_operator(op)
        if scope:
            self.kb.revise_operator(failure.operator, narrowed(failed, scope), provenance)
            self.reporter.emit("event", f"{name} stands for {failure.operator} where "
                               + ", ".join(f"{p} = {v}" for p, v in scope.items()) + "; it stays for the rest")
        else:
            self.kb.disable_operator(failure.operator, provenance)
        self.store.add_learned(name, learner, evidence, tasks)
        return op

    def _record_models(self, label: str, failed: str, diagnosis: Diagnosis, used: list[str], steps: int,
                       episodes: int, started: float, curve) -> None:
        record = LearningRecord(label, failed, diagnosis, steps, episodes, True, time.perf_counter() - started,
                                curve, operators=used, evaluation=float("nan"), closed_by="models")
        self.records.append(record)
        self.reporter.emit("event", f"the planner closed the gap of {failed} after {steps} learning steps, "
                           f"with observed action models: {', '.join(used)}")
        for name in used:
            self.reporter.emit("learned", format_operator(self.kb.operators[name]))

    def refine_on_success(self, label: str, name: str, args: tuple[str, ...], before: State,
                          observed: State) -> None:
        """A learned executor reached its goal in novelty ``label``: its run is one more piece
        of evidence."""
        self.store.evidence[name].add(before, observed)
        remodel(self.kb, name, args, self.store.evidence[name], Provenance("learned", label))


def _contradicted(kb: KnowledgeBase, failure: Failure) -> bool:
    """Whether the world changed a count the operator's effects name otherwise than they say."""
    op = kb.operators[failure.operator]
    predicted = kb.apply(failure.operator, failure.args, failure.before)
    named = {ref for ref in predicted.values if predicted.values[ref] != failure.before.values.get(ref, 0)}
    return observed(op) or any(failure.observed.values.get(ref, 0) != predicted.values[ref] for ref in named)
