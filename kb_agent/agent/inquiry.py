"""Recovery by experiments (beyond the paper): plan with what is known, and where no plan
exists, run the experiment that teaches most.

At an impasse (an operator failed, or no plan exists) the agent, in the episode it is in:

1. learns rules for every env action from all it saw (:mod:`kb_agent.agent.action_models`,
   each outcome seen once is evidence enough: actions are deterministic until shown not to be);
2. asks the planner for a plan to the task goal with the KB and those rules (the failed
   operator left out, or, a lifted one, only its groundings whose env action failed:
   ``approach`` toward a new entity X never failed and is how X is reached; and where a
   new entity's presence tells where the failed grounding works, that *gate* is one more
   precondition of all its groundings, :func:`~kb_agent.agent.action_models.rules.suspicions`);
   if there is one it follows it, monitoring every step: a surprise (the world did
   something the model did not predict) is new evidence, and it goes back to 1; a chance
   step that misses from one state more often than its luck allows is blocked there
   (:mod:`kb_agent.agent.luck`), which is evidence too;
3. if there is none, it runs the experiment with the largest expected information gain
   (:mod:`kb_agent.agent.curiosity`: an env action in a nearby context whose outcome the
   models cannot vouch for); when none is left, a *role experiment*
   (:mod:`kb_agent.agent.roles`: a known operator with a new entity in a gone one's place),
   then an *amount experiment* (:mod:`kb_agent.agent.amounts`: the failed operator carrying
   more of what it consumes), then a *doubt experiment* (:mod:`kb_agent.agent.doubts`: a learned rule's chosen
   condition made false, the rest of it true), each context reached by the planner. It
   takes the steps, logs the outcome, and goes back to 1. An experiment's action is taken
   as its executor takes it (an approach walled off clears its way, :mod:`kb_agent.agent.ways`;
   an action done on the spot is tried where it worked before, :mod:`kb_agent.agent.places`),
   and where the failed step works so, it stands as written.

It stops when the goal is reached (the rules that explain the steps taken on the way, and
those a plan from the episode's start uses, join the KB as observed operators), or when its
step budget is spent: then the models join the KB all the same where they plan the goal from
where the episode began and where the operator failed (the experiments used up what the goal
needs; the next episode tries them), else recovery falls back to the paper's RL, whose
transitions feed the same models. No rule is ever contradicted by a transition seen: the
covering learner excludes every counter-example.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import replace

from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.action_models.closing import Gate, ModelGaps, explains, observed
from kb_agent.agent.action_models.rules import suspicions
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.curiosity import Curiosity, Experiment
from kb_agent.agent.detector import Detector
from kb_agent.agent.diagnosis import diagnose
from kb_agent.agent.executors import ScriptedExecutor, lifted_template
from kb_agent.agent.session import Session
from kb_agent.agent.templates import entities_in, groundings, template_match, template_params
from kb_agent.agent.luck import Luck, Misses
from kb_agent.agent.methods import LearningBudget
from kb_agent.agent.monitor import Failure, check
from kb_agent.agent.reachability import unreachable
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.store import ExecutorStore
from kb_agent.agent.sources import Impasse, Refusal, one_action, refusal_of, run_probe, sources
from kb_agent.kb import And, Atom, Equals, FluentRef, KnowledgeBase, Or, Provenance, State, conjuncts, walk
from kb_agent.kb.reachability import depth, fact_layers, ground_operators
from kb_agent.planning import Planner, PlanStatus



class Inquiry:
    """Experiments at an impasse (see the module docstring)."""

    def __init__(self, kb: KnowledgeBase, detector: Detector, store: ExecutorStore, log: TransitionLog,
                 gaps: ModelGaps, planner: Planner, budget: LearningBudget, reporter: QuietReporter,
                 luck: Luck | None = None):
        self.kb, self.detector, self.store, self.log, self.gaps = kb, detector, store, log, gaps
        self.planner, self.budget, self.reporter = planner, budget, reporter
        self.luck = luck or Luck()  # the agent's: an experiment's step counts as the plan's do
        self._unlucky = Misses(self.luck)  # misses of a chance step per (action, state), this impasse
        self._failing: dict[str, list[tuple[str, ...]]] = {}  # KB operators failed at this impasse, with where
        self._spared: dict[str, tuple[dict[str, str], ...]] = {}  # their failed groundings (see _scopes)
        self._gates: dict[str, Gate] = {}  # what blocks lifted operators, for all their groundings (see _gated)
        self.curiosity = Curiosity(kb, detector, store, log)
        self._lifelong: dict = {}  # the experiment sources kept for the agent's life (see kb_agent.agent.sources)
        self._sources: list = []
        self.made: Counter[str] = Counter()  # every experiment made in the agent's life, by kind
        self._refused: list[Refusal] = []  # the steps refused at this impasse where the KB's precondition held
        self._gone: set[str] = set()  # KB operators with no parameters refused in a plan at this impasse
        self._start: State | None = None  # where the episode of this impasse began
        self._most: dict = {}
        self._far: set[tuple[str, str]] = set()  # (kind, probe) too far for the steps left at this impasse

    def recover(self, label: str, failure: Failure | None, session: Session, episode_start: dict):
        """Experiment and plan until the task goal is reached in this episode; the observed
        operators adopted (KB changed), or None when the budget or the episode ran out. Where
        it ran out but the models plan the goal from where the episode began and where the
        operator failed (what the experiments used up is what the goal needs), they are
        adopted all the same, in a record that did not reach the goal (``reached`` False).
        The planner is hurried meanwhile (:meth:`Planner.hurried`): a plan that does not come
        within its timeout is no plan yet, and the experiments go on."""
        with self.planner.hurried():
            return self._recover(label, failure, session, episode_start)

    def _recover(self, label: str, failure: Failure | None, session: Session, episode_start: dict):
        failed = failure.operator if failure is not None else ""
        left_out = failed  # the operator the trial KB leaves out (none once its executor repairs it)
        provenance, self.curiosity.label = Provenance("observed", label), label
        first, started, made_before = session.steps, time.perf_counter(), sum(self.made.values())
        seen_from, self._unlucky = len(session.transitions), Misses(self.luck)
        # the KB operators that failed here, with their arguments: those groundings go, the rest stands
        self._failing = {failure.operator: [failure.args]} if failure is not None else {}
        self._gone = set()
        self._start = self.detector.state(episode_start)
        self._most = dict(self.log.peak)  # what the world was seen to supply before this impasse
        self._far = set()
        planned: tuple | None = None  # (models, state) last planned from without a plan, experiments since
        held = 0  # experiments to make before the next plan, after one that timed out
        self._sources = sources(self._lifelong)  # the experiment sources, fresh for this impasse
        self._refused = [r for r in (refusal_of(self.kb, self.store, failure),) if r is not None]
        while session.steps - first < self.budget.experiment_steps and not session.done:
            rules, trial = self.models(left_out, provenance, self._failing)
            models = tuple(str(op) for op in trial.operators.values() if op.enabled)
            due = planned is None or planned[0] != models or planned[2] >= DEFAULTS.replan_every
            if due and held <= 0:
                # the relaxed reachability spares the planner goals it cannot reach
                plan = None if unreachable(trial, session.state, explain=False)[0] else self.planner.solve(trial, init=session.state)
                if plan is not None and plan.solved and self._follow(trial, plan, session):
                    planned = None
                    continue
                planned = (models, session.state, 0)
                # a plan the planner could not settle in time waits for more evidence: the
                # next models after one experiment are much the same problem, searched as long
                held = DEFAULTS.replan_every if plan is not None and plan.status is PlanStatus.TIMEOUT else 0
            elif planned is None:
                planned = (models, session.state, 0)
            experiment = self.curiosity.choose(trial, session.state, session.info, failure)
            if experiment is None and planned[1] != session.state:
                planned = None  # nothing left to try here: plan once more from where it is
                continue
            if experiment is None and (probe := self._probe(rules, trial, session, failure)) is not None:
                self.made[probe[0].kind] += 1
                self.reporter.emit("event", f"{probe[0].kind} experiment: {probe[1]}")
                left = min(self.budget.experiment_steps - (session.steps - first), session.max_steps - session.steps)
                outcome = run_probe(trial, probe[1], session, self.planner, self._follow, left)
                held -= 1
                if outcome.far:  # not made: the source may make it at an impasse with more steps left
                    self.made[probe[0].kind] -= 1
                    self._far.add((probe[0].kind, str(probe[1])))
                    self.reporter.emit("event", f"not made: its context is {outcome.far} steps away, "
                                       f"{left} are left")
                    continue
                probe[0].observe(probe[1], outcome)
                if outcome.reached and not outcome.effect and (refused := probe[1].refused_step()) is not None:
                    self._refused.append(refused)  # refused there too: may need more
                planned = None
                continue
            if experiment is None:
                experiment = self.curiosity.choose(trial, session.state, session.info, failure, last_resort=True)
            if experiment is None:
                break
            self.made["one-step"] += 1
            planned, held = (planned[0], planned[1], planned[2] + 1), held - 1
            if self._run(trial, experiment, session) and left_out in self.kb.operators \
                    and one_action(self.kb, self.store, left_out, failure.args) == experiment.action:
                # the failed step works as its executor takes it: it stands, as the KB wrote it
                left_out, self._failing = "", {op: args for op, args in self._failing.items() if op != failed}
                self.reporter.emit("event", f"{experiment.action} worked as its executor repairs a miss: "
                                   f"{failure.operator} stands as it was")
            self._meet(session, label, episode_start)
        experiments = sum(self.made.values()) - made_before
        reached = session.info["is_success"]
        if reached or experiments:
            rules, trial = self.models(left_out, provenance, self._failing)  # with what the last steps showed
        if not reached:
            # what the experiments used up may be what the goal needs: the models that plan it
            # from where the episode began and where the operator failed are kept all the same
            starts = [self.detector.state(episode_start), *([failure.before] if failure is not None else [])]
            plans = [self.planner.solve(trial, init=state) for state in starts] if experiments else []
            if plans and all(p.solved for p in plans) and any(observed(trial.operators[s.operator]) for s in plans[0].plan):
                used = self._adopt(trial, rules, left_out, episode_start, session.transitions[seen_from:], provenance)
                self.reporter.emit("event", f"{experiments} experiments in {session.steps - first} env steps: "
                                   "their models plan the goal from where the episode began, not from here")
                return self._record(label, failed, started, used, experiments, reached=False)
            self.reporter.emit("event", f"experiments: {experiments} in {session.steps - first} env steps left "
                               "the gap open")
            return None
        used = self._adopt(trial, rules, left_out, episode_start, session.transitions[seen_from:], provenance)
        self.reporter.emit("event", f"{experiments} experiments and the plans they allowed took "
                           f"{session.steps - first} env steps to the goal")
        return self._record(label, failed, started, used, experiments)

    @staticmethod
    def _record(label: str, failed: str, started: float, used: list[str], experiments: int,
                reached: bool = True) -> LearningRecord:
        return LearningRecord(label, failed or "no plan", None, 0, 0, reached, time.perf_counter() - started, [],
                              operators=used, evaluation=float("nan"), closed_by="experiments",
                              experiments=experiments)

    def _meet(self, session: Session, label: str, episode_start: dict) -> None:
        """What an experiment showed that the KB has no name for (a state never seen before,
        e.g. a state S an entity took on after one interaction) joins it, as at a diagnosis, so the
        contexts that follow tell it apart and the rules can test it."""
        unknowns = self.detector.unknowns(session.info)
        if unknowns.entities or unknowns.states:
            diagnose(self.kb, self.detector, None, session.info, label, episode_start)
            self.log.follow(self.kb)

    def models(self, failed: str, provenance: Provenance, failing: dict[str, list[tuple[str, ...]]] | None = None):
        """Rules from all evidence (for a KB action with chance outcomes, where it can work), and a trial KB with
        them and without the failed operator (or, of the lifted ones ``failing`` names, without
        the groundings that failed; gated where a new thing tells where they work); with
        ``failing`` (at an impasse), without the KB operators with no parameters that the
        world refused in a plan there too."""
        self.curiosity.label = provenance.novelty
        names = self.detector.names
        # a chance outcome of an action the KB models is a miss to replan on; of one it does
        # not (stepping, whose outcome hangs on where the agent is), there is nothing to learn
        modelled, new = self.curiosity.modelled(self.kb, self.log.actions())[0], self.curiosity.new()
        families, entities = self._families(), new & set(self.kb.entities)
        suspected = suspicions(self.log, self.log.chance & modelled, {FluentRef(names.world, (e,)) for e in entities},
                               families, self._foreseen(families, entities))
        self._spared = {op: scopes for op, args in (failing or {}).items() if (scopes := self._scopes(op, args))}
        self._gates = {op: gate for op in sorted(set(families.values())) if (gate := self._gated(op, families, suspected))}
        rules, trial = self.gaps.trial(failed, provenance, self._spared, self._gates, min_support=1,
                                       anchored=(names.facing,), cautious=new & set(self.kb.predicates),
                                       held=(names.selected,), nothing=names.nothing,
                                       actions=[a for a in self.log.actions() if a not in self.log.chance or a in modelled],
                                       by_chance=self.log.chance & modelled, suspected=suspected)
        for name in (self._gone if failing is not None else set()) & set(trial.operators):
            trial.operators[name] = replace(trial.operators[name], enabled=False)
        return rules, trial

    def _gated(self, operator: str, families: dict[str, str], suspected: dict) -> Gate | None:
        """What a lifted operator needs, learned from a grounding of it that failed: the
        suspect's condition, unless a parameter its action names is the suspect's entity
        (``(or (= ?to X) (<= (world X) 0))``: any target is approached once no X is left, and
        X itself to remove it), with the scopes of its suspected actions (``{"?to": "Y"}``),
        whose failures the gate now explains. None when none of its
        actions is suspected."""
        actions = sorted(a for a in suspected if families.get(a) == operator)
        if not actions:
            return None
        condition = min((suspected[a] for a in actions), key=str)
        template = self.store.get(operator).template[0]
        shown = template_params(template)
        answered = tuple({f"?{k}": v for k, v in template_match(template, a).items()} for a in actions)
        return Gate(Or((*(Equals(f"?{name}", condition.feature.args[0]) for name in shown), condition.formula())),
                    answered)

    def _foreseen(self, families: dict[str, str], new: set[str]):
        """Whether the lifted operator an env action's family carries out says, by what it
        needs apart from the new things (a gate on them is what is being learned, not what
        was known), that the action could not work in a state: ``select I`` with no
        I carried."""
        universe = self.kb.universe()
        known = {name: (replace(op, precondition=And(tuple(c for c in conjuncts(op.precondition)
                                                              if not _names(c) & new))),
                        self.store.get(name).template[0])
                 for name in set(families.values()) if (op := self.kb.operators.get(name)) is not None}

        def foreseen(action: str, state: State) -> bool:
            if families.get(action) not in known:
                return False
            op, template = known[families[action]]
            return not any(op.applicable(args, state, universe)
                           for args in groundings(op, template, action, entities_in(state)))
        return foreseen

    def _families(self) -> dict[str, str]:
        """Env action -> the operator whose one-action template with a parameter carries it
        out (``approach X`` -> ``approach``)."""
        families = {}
        for name, executor in self.store.executors.items():
            if (template := lifted_template(executor)) is not None:
                families.update({a: name for a in self.log.actions() if template_match(template, a)})
        return families

    def _probe(self, rules, trial: KnowledgeBase, session: Session, failure: Failure | None):
        """The next experiment of the sources (:mod:`kb_agent.agent.sources`), with its source:
        the candidate whose context is fewest relaxed steps away, ties to the earlier source
        (None: none left, or none within the relaxation's reach)."""
        names = self.detector.names
        worth = lambda: {a for a, r in self.curiosity.ranks(  # noqa: E731
            trial, [a for a in session.info["action_names"] if a not in self.log.chance], failure).items() if r}
        ground = ground_operators(trial)
        layers = fact_layers(ground, session.state) if ground is not None else None
        impasse = Impasse(self.kb, trial, self.store, failure, session.state, tuple(session.info["action_names"]),
                          self.curiosity.new(), names, rules, worth, self.log.tried, self._refused,
                          set(layers) if layers is not None else None, self._start, lambda ref: self._most.get(ref, 0))
        best = None
        for order, source in enumerate(self._sources):
            for rank, probe in enumerate(p for p in source.candidates(impasse) if (source.kind, str(p)) not in self._far):
                cost = depth(layers, probe.context, session.state) if layers is not None else 0
                # out of the relaxation's reach now; the models may reach it after the next step
                if cost is not None and (best is None or (cost, order, rank) < best[0]):
                    best = ((cost, order, rank), source, probe)
        return None if best is None else best[1:]

    # --- acting ---------------------------------------------------------------------------

    def _run(self, trial: KnowledgeBase, experiment: Experiment, session: Session) -> bool:
        """Take the setup steps (stopping at the first the model mispredicts), then the action,
        as an executor takes it: where it does nothing, a way cleared or a place sought
        (:meth:`Session.seek`). True when it worked only so."""
        for action in experiment.setup:
            expected = self.curiosity.predict(trial, action, session.state)
            if not session.step(action) or session.done or session.state != expected:
                return False
        if session.step(experiment.action) and not session.info["action_effect"] and not session.done:
            return session.seek(experiment.action)
        return False

    def _follow(self, trial: KnowledgeBase, plan, session: Session) -> bool:
        """Follow a plan of the trial KB, monitoring each step, until done or surprised;
        False when it could not take a single step."""
        first_step = session.steps
        for step in plan.plan:
            op = trial.operators[step.operator]
            executor = (ScriptedExecutor(trial, step.operator, (op.meta.action,)) if op.meta.action
                        else self.store.get(step.operator))
            before, first = session.state, len(session.transitions)
            outcome = executor.run(session, step.args)
            effect = any(t.effect for t in session.transitions[first:]) and outcome.missed is None
            failure = check(trial, step.operator, step.args, before, outcome.judged(session.state), effect)
            blocked = failure is not None and failure.blocking
            if len(actions := executor.actions(step.args)) == 1:
                # a KB operator's grounding that failed goes too, unless its action may be unlucky
                lucky = not self._count(actions[0], before, not blocked) and actions[0] in self.log.chance
                if blocked and not lucky and not observed(op) and step.args:
                    self._failing.setdefault(step.operator, []).append(step.args)
                elif blocked and not lucky and not observed(op):
                    # its one grounding: planned again, it is the same refusal until the
                    # experiments' steps run out (the action now does another thing)
                    self._gone.add(step.operator)
            if failure is not None or session.done:
                break  # a surprise is evidence: the caller learns from it and plans again
        return session.steps > first_step

    def _count(self, action: str, before: State, hit: bool) -> bool:
        """A single-action step's luck; a chance action that missed from one state more often
        than its rate allows is blocked there (True), so the rules are learned again without it
        (else the planner counts on the outcome it wants from there, and every plan is the same
        miss: a target behind an entity X approached until the experiments' steps run out; see
        docs/decisions/evidence.md)."""
        self.luck.count(action, hit)
        if hit or action not in self.log.chance:
            return False
        key = (action, before)
        run = self._unlucky.add(key)
        if not self._unlucky.ran_out(key, action):
            return False
        self.reporter.emit("event", f"{action} missed {run} times from one state: blocked there")
        self.log.block(action, before)
        self._unlucky.block(key, action)
        return True

    def _adopt(self, trial: KnowledgeBase, rules, failed: str, episode_start: dict, seen: list,
               provenance: Provenance) -> list[str]:
        """The rules that join the KB (the failed operator disabled): those a plan from the
        episode's start uses (the KB must plan the next episode from its start), and those
        that explain a step on the way to the goal in this episode (``seen``, but a repair's
        walk, which followed the map: a plan from the start may skip a step the models do not
        yet know is needed: a new state S cleared from a station before anything was crafted
        there; see docs/decisions/evidence.md)."""
        again = self.planner.solve(trial, init=self.detector.state(episode_start))
        used = {s.operator for s in again.plan if observed(trial.operators[s.operator])} if again.solved else set()
        used |= {name for name, op in trial.operators.items() if op.enabled and observed(op) and any(
            t.action == op.meta.action and explains(trial, name, (), t.before, t.after) for t in seen if not t.walked)}
        return self.gaps.adopt(rules, failed, used, provenance, self._spared, self._gates)

    def _scopes(self, operator: str, groundings: list[tuple[str, ...]]) -> tuple[dict[str, str], ...]:
        """The scopes of an operator's failed groundings: the parameters its one env action
        names (``approach {to}``: ``{"?to": "X"}``); none (the failed operator
        goes whole, another stays) where its executor is not one action naming some."""
        executor, op = self.store.get(operator), self.kb.operators.get(operator)
        if not isinstance(executor, ScriptedExecutor) or len(executor.template) != 1 or op is None:
            return ()
        scopes = []
        for args in groundings:
            shown = template_match(executor.template[0], executor.actions(args)[0]) or {}
            scope = {param: value for param, value in op.binding(args).items() if param.lstrip("?") in shown}
            if not scope:
                return ()
            scopes.append(scope)
        return tuple(dict(t) for t in dict.fromkeys(tuple(sorted(s.items())) for s in scopes))


def _names(formula) -> set[str]:
    """The entities a formula names (in atoms, counts and equalities)."""
    names: set[str] = set()
    for node in walk(formula):
        if isinstance(node, (Atom, FluentRef)):
            names.update(node.args)
        elif isinstance(node, Equals):
            names.update((node.left, node.right))
    return names
