"""The agent: plan, execute operator by operator, monitor, and hand failures to recovery.

>>> agent = Agent.from_domain("domains/pogostick", method="rapid_her_tl")   # doctest: +SKIP
>>> agent.enter_novelty(novelty)                                            # doctest: +SKIP
>>> result = agent.run_episode(make_env("domains/pogostick", [novelty]), seed=0)  # doctest: +SKIP

Each episode: plan with ENHSP from the detected state; run each operator's executor; the
monitor compares the KB's expected effects with what the detector sees; a blocking failure
goes to :class:`~kb_agent.agent.recovery.Recovery`, and the agent replans.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from kb_agent import resources
from kb_agent.agent.action_models import ModelGaps, TransitionLog
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.detector import Detector
from kb_agent.agent.diagnosis import entity_type
from kb_agent.agent.eras import Eras, Refutations, held_elsewhere
from kb_agent.agent.executors import Outcome
from kb_agent.agent.session import Session, Transition
from kb_agent.agent.templates import names_an_action
from kb_agent.agent.inquiry import Inquiry
from kb_agent.agent.luck import Chance, Luck, Misses
from kb_agent.agent.methods import DEFAULT_METHOD, LearningBudget, get_method
from kb_agent.agent.monitor import Failure, FailureKind, check
from kb_agent.agent.places import Places
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.recovery import Recovery
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.rl import ExecutorTrainer
from kb_agent.agent.spec import AgentSpec, load_agent_spec
from kb_agent.agent.store import ExecutorStore
from kb_agent.errors import KBAgentError
from kb_agent.kb import Entity, KnowledgeBase, Predicate, Provenance, SlotsFull, State
from kb_agent.pddl import read_dir
from kb_agent.planning import Planner, PlanResult, PlanStatus



@dataclass
class EpisodeResult:
    success: bool
    steps: int
    plans: int = 0
    failures: list[Failure] = field(default_factory=list)
    learned: list[str] = field(default_factory=list)  # names of the operators written back
    events: list[str] = field(default_factory=list)
    # superseded versions a plan used where the current operators gave none, or brought back
    # by a surprise they explained (:meth:`~kb_agent.agent.eras.Eras.recall`), in an episode that reached the goal:
    # the world (or this part of it) is one the KB passed through
    recalled: list[str] = field(default_factory=list)


class Agent:
    """A knowledge-based agent over one KnowledgeBase (see the module docstring)."""

    plans = True  # the methods it runs plan with the KB (all but the pure-HER baseline)

    def __init__(self, kb: KnowledgeBase, spec: AgentSpec, method: str = DEFAULT_METHOD,
                 budget: LearningBudget | None = None, planner: Planner | None = None, seed: int = 0,
                 reporter: QuietReporter | None = None, max_steps: int = 400, models: TransitionLog | None = None,
                 places: Places | None = None):
        self.kb, self.spec, self.method = kb, spec, get_method(method)
        if self.method.planning != self.plans:
            raise KBAgentError(f"method {method!r} is for {'an Agent' if self.method.planning else 'a HERAgent'}; "
                               "kb_agent.agent.agent_class(method) gives the class of a method")
        self.budget = budget or LearningBudget()
        # an agent meets the same problem over many episodes: one it timed out on is not waited out again
        self.planner = planner or Planner(timeout=10.0, retry_timeouts=False)
        self.seed, self.max_steps = seed, max_steps
        self.reporter = reporter or QuietReporter()
        self.detector = Detector(kb, spec.detector)
        self.store = ExecutorStore(kb, spec.executors, self.budget.episode_steps)
        self.models = models or TransitionLog()  # every transition seen, for action models
        self.places = places or Places()  # where each action that worked was taken, from the LiDAR
        self.label = "initial"  # the novelty the agent is in: the provenance of what it learns
        self.luck = Luck()  # how often each action did what its step said, this novelty
        if not any(kb.slots.capacity.values()):
            p = spec.placeholders
            kb.reserve_slots(entity=p.entities, action=p.actions, goal=p.goals)
        modelling = self.budget.action_models
        self.trainer = ExecutorTrainer(kb, self.detector, self.method, self.budget,
                                       self.models if modelling else None, self.reporter, seed,
                                       places=self.places if modelling else None)
        gaps = ModelGaps(kb, self.store, self.models, self.planner, presence=(self.detector.names.world,))
        inquiry = Inquiry(kb, self.detector, self.store, self.models, gaps, self.planner, self.budget, self.reporter,
                          self.luck)
        self.recovery = Recovery(kb, self.detector, self.store, self.models, gaps, self.trainer, inquiry,
                                 self.method, self.budget, self.reporter)
        self.eras = Eras(kb, self.store, self.models, self.planner, self.reporter)  # the worlds passed through
        self.chance = Chance(kb, self.store, self.models, self.luck, self.reporter,
                             retries=self.method.experiments and self.budget.action_models)

    @classmethod
    def from_domain(cls, domain_dir: str | Path, **kwargs) -> Agent:
        """An agent over a domain folder (or a shipped domain's name): its PDDL, its
        agent.yaml, and any saved executors."""
        domain_dir = resources.domain_dir(domain_dir)
        agent = cls(read_dir(domain_dir), load_agent_spec(domain_dir),
                    models=TransitionLog.load(domain_dir / "transitions.json.gz"),
                    places=Places.load(domain_dir / "places.json"), **kwargs)
        agent.store.load(domain_dir)
        agent.store.check_complete()
        return agent

    @property
    def records(self) -> list[LearningRecord]:
        """Every learning attempt so far, in order."""
        return self.recovery.records

    def enter_novelty(self, label: str) -> None:
        """From now on the agent is in novelty ``label`` (``initial``: the world as it was):
        what it learns is recorded with it, and its action models start a new era."""
        self.label = label
        self.luck.start(label)
        self.eras.enter()

    # --- the loop --------------------------------------------------------------------

    def start(self, env, seed: int | None) -> Session:
        """A new episode: reset, first contact, and the transition log told where it is."""
        modelling = self.budget.action_models
        session = Session(env, self.detector, max_steps=self.max_steps, log=self.models if modelling else None,
                          places=self.places if modelling else None)
        session.reset(seed=seed)
        self.meet(session.info)
        self.models.start_era(self.label)
        self.models.follow(self.kb)
        return session

    def run_episode(self, env, seed: int | None = None, learn: bool = True, surprises: bool = True) -> EpisodeResult:
        """One task episode: plan, act, and (when ``learn``) recover from failures and (when
        ``surprises`` too) revise the models a surprise contradicts; without learning, a step
        that changed the world otherwise than the KB said is replanned from, and a current
        operator the world refuses past the retries allowed to chance is set aside for the
        rest of the episode, the versions held in earlier worlds planned with instead. Where
        the current operators give no plan, superseded versions are tried as hypotheses
        (:meth:`Eras.plan <kb_agent.agent.eras.Eras.plan>`); one whose step fails is dropped for the episode (learning
        off, past the retries allowed to chance, as for a current version), and so is one a
        step of the episode contradicted (:class:`~kb_agent.agent.eras.Refutations`). Learning
        off, the operators carried out by env actions this world lacks (its
        ``info["action_names"]``) are set aside from the first plan."""
        session = self.start(env, seed)
        episode_start = session.info  # a gap closed by models must be closed from here too
        result = EpisodeResult(False, 0)
        seen: set[tuple] = set()  # the failures recovered from in this episode
        misses: dict[tuple, int] = {}  # learning off: how often each failure came
        unlucky = Misses(self.luck)  # misses taken for chance, per step and state
        dropped: set[str] = set()  # superseded versions that surprised in this episode
        # versions whose env actions this world lacks; learning off, current ones are set aside at once
        absent = self.store.unavailable(self.kb, session.info["action_names"])
        doubted = set() if learn else {n for n in absent if self.kb.operators[n].enabled}
        if doubted:  # learning off: current versions the world refused here, set aside
            self.reporter.emit("event", f"this world has no action for {', '.join(sorted(doubted))}: planning without")
        recalled: set[str] = set()  # superseded versions planned with
        refuted = Refutations(self.kb, self.store, self.models.chance)  # versions this episode's steps contradicted
        allowed = 0 if learn else DEFAULTS.luck_retries  # contradictions taken for chance
        for _ in range(DEFAULTS.replans if learn else DEFAULTS.eval_replans):
            if session.info["is_success"] or session.done:
                break
            # the KB planned with: the agent's own, less the versions set aside in this episode
            current = self.eras.trials.with_enabled(self.kb, [], doubted) if doubted else self.kb
            with self.planner.purpose("evaluation" if not learn else "replan" if result.plans else "plan"):
                plan = self.planner.solve(current, init=session.state)
            result.plans += 1
            if not plan.solved:
                if self.adopt_unknowns(session.info):
                    continue
                refuted.read(session.transitions)
                with self.planner.purpose("evaluation" if not learn else "replan"):
                    plan = self.eras.plan(session.state, dropped | absent | refuted.beyond(allowed), current) or plan
                recalled |= {s.operator for s in plan.plan if held_elsewhere(self.kb.operators[s.operator])}
            if not plan.solved:
                result.events.append(f"planning {plan.status.value}: {plan.message}")
                self.reporter.emit("event", result.events[-1])
                # no plan, or none in time, may be a gap in the KB; an engine that cannot run or
                # read the problem (unavailable, unsupported, an error) is not, and nothing learned helps
                records = len(self.records)
                if learn and plan.status in (PlanStatus.UNSOLVABLE, PlanStatus.TIMEOUT) and \
                        self._recovering(self.recovery.no_plan, self.label, session, episode_start):
                    result.learned += [name for r in self.records[records:] for name in r.operators]
                    if all(r.reached for r in self.records[records:]):
                        continue  # (else its models plan the goal from the start, not from here)
                break
            self.reporter.emit("plan", plan)
            failure, start_info = self.execute(session, plan, learn)
            if failure is None:
                continue
            key = (failure.operator, failure.args, failure.kind, failure.before)
            if not self.kb.operators[failure.operator].enabled:  # a hypothesis the world refuted
                misses[key] = misses.get(key, 0) + 1
                if not learn and misses[key] <= DEFAULTS.luck_retries:
                    continue  # learning off, as for a current version: a step may fail by chance
                dropped.add(failure.operator)
                self.reporter.emit("event", f"{failure.operator}, superseded, does not hold here: dropped")
                continue
            result.failures.append(failure)
            if not failure.blocking:
                self.reporter.emit("event", f"unexpected effect of {failure.operator}: {', '.join(failure.unexpected)}")
                if learn and surprises and (back := self.eras.recall(self.label, failure, session.transitions, dropped)):
                    recalled.add(back)
                    continue
                if learn and surprises and self._recovering(self.recovery.revise, self.label, failure,
                                                            session.transitions):
                    result.learned += self.records[-1].operators
                continue
            if not learn and failure.kind is not FailureKind.PRECONDITION:
                continue  # the world moved elsewhere than the KB said: replan from there (FF-Replan)
            if self.chance.unlucky(failure, unlucky, learn):
                continue  # not a gap: the action works by chance
            if learn and self.chance.retried(session, failure):
                self.reporter.emit("event", f"{failure.operator} worked when tried again: it works by chance")
                continue
            if learn and (back := self.eras.recall(self.label, failure, session.transitions, dropped)):
                recalled.add(back)
                continue
            again = key in seen
            seen.add(key)
            misses[key] = misses.get(key, 0) + 1
            if not learn and misses[key] <= DEFAULTS.luck_retries:
                continue  # replanned from here: a world that moves may allow next time what it refused
            if not learn and failure.operator not in doubted and self.eras.superseded(dropped):
                # an earlier world may be back: the versions that held there are planned with
                doubted.add(failure.operator)
                self.reporter.emit("event", f"{failure.operator} is refused here: planning without it")
                continue
            if again and learn:  # what was learned from it did not hold: a loop, escalated to RL
                self.reporter.emit("event", f"{failure.operator} failed again as before: RL takes over")
            records = len(self.records)
            if not learn or not self._recovering(self.recovery.recover, self.label, failure,
                                                 (episode_start, start_info, session.info), env, session,
                                                 escalate=again):
                break
            result.learned += [name for r in self.records[records:] for name in r.operators]
            if any(not r.reached for r in self.records[records:]):
                break  # its models plan the goal from where the episode began, not from here
        result.success, result.steps = bool(session.info["is_success"]), session.steps
        result.recalled = sorted(recalled - dropped) if result.success else []
        return result

    def meet(self, info: dict[str, Any]) -> None:
        """At first contact, the env's actions are the known primitive actions, and every
        executor agent.yaml gives must name some of them (``craft_stik`` is a typo, not a
        novelty to learn)."""
        if self.kb.actions:
            return
        for action in info["action_names"]:
            self.kb.add_action(action, "initial")
        held = self.detector.names.selected
        if "selected" in info and held not in self.kb.predicates and held not in self.kb.fluents:
            # the world says what is held; a KB with no word for it could see no condition on it
            self.kb.add_predicate(Predicate(held, (("?x", entity_type(self.kb, self.detector)),),
                                            provenance=Provenance("observed", self.label)))
        for name, templates in self.spec.executors.items():
            for template in templates:
                if not names_an_action(template, info["action_names"]):
                    raise KBAgentError(f"agent.yaml [executors.{name}]: {template!r} names no action of the "
                                       f"world; its actions are {', '.join(info['action_names'])}")

    def _recovering(self, step, *args, **kwargs):
        """``step(*args, **kwargs)`` with its planner calls counted as recovery's."""
        with self.planner.purpose("recovery"):
            return step(*args, **kwargs)

    @property
    def experiments(self) -> Counter:
        """Every experiment made in the agent's life, by kind (what recovery's log names)."""
        return self.recovery.inquiry.made

    def plan(self, state: State) -> PlanResult:
        """A plan from ``state`` to the task goal (cached: an unchanged KB costs no JVM)."""
        return self.planner.solve(self.kb, init=state)

    def adopt_unknowns(self, info: dict[str, Any], actions: bool = False) -> bool:
        """Give unknown entities (and, if asked, actions) KB names and slots, e.g. when no plan
        exists because the agent faces an entity the KB cannot name; True if any were added."""
        unknowns = self.detector.unknowns(info)
        if not unknowns.entities and not (actions and unknowns.actions):
            return False
        provenance = Provenance("novelty", self.label)
        try:
            for name in sorted(unknowns.entities):
                self.kb.add_entity(Entity(name, entity_type(self.kb, self.detector), True, provenance))
                self.kb.fill_placeholder("entity", name, provenance)
            for name in sorted(unknowns.actions) if actions else ():
                self.kb.add_action(name, provenance)
                self.kb.fill_placeholder("action", name, provenance)
        except SlotsFull as err:  # the KB can name it, but no network will see it
            self.reporter.emit("warning", str(err))
        self.models.follow(self.kb)
        return True

    def execute(self, session: Session, plan: PlanResult, learn: bool = True) -> tuple[Failure | None, dict]:
        """Run the plan's operators in turn; the first failure and the info it started from."""
        for i, step in enumerate(plan.plan):
            executor = self.store.get(step.operator)
            if executor is None:
                raise KBAgentError(f"operator {step.operator!r} has no executor: add it to agent.yaml's executors")
            start_info, before = session.info, session.state
            if not executor.can_start(step.args, before):
                return None, start_info  # the state is not what the plan assumed: replan
            first = len(session.transitions)
            if self.store.learned(step.operator) is not None:  # it keeps what the plan's rest needs
                rest = [(s.operator, tuple(s.args)) for s in plan.plan[i + 1:]]
                outcome = executor.run(session, step.args, self.store.keeping(step.operator, tuple(step.args), rest))
            else:
                outcome = executor.run(session, step.args)
            failure = self.monitor(step.operator, step.args, before, session, outcome, session.transitions[first:],
                                   learn)
            # scripted and observed steps (a superseded version's miss is its model's, not luck's)
            if len(actions := executor.actions(step.args)) == 1 and self.kb.operators[step.operator].enabled:
                self.luck.count(actions[0], failure is None or not failure.blocking)
            if failure is not None:
                return failure, start_info
            if session.done:
                break
        return None, session.info

    def monitor(self, name: str, args: tuple[str, ...], before: State, session: Session, outcome: Outcome,
                taken: list[Transition], learn: bool = True) -> Failure | None:
        """The failure of one operator's run, or None when the world did what the KB said
        (a learned executor's success is more evidence for its model only while learning)."""
        observed = session.state
        any_effect = any(t.effect for t in taken)
        reason = session.info.get("reason", "")
        if outcome.missed is not None:  # a lone action that did nothing, unrepaired: judged where it missed
            (observed, reason), any_effect = outcome.missed, False
        learned = self.store.learned(name)
        if learned is None:
            return check(self.kb, name, args, before, observed, any_effect, reason)
        # learned: success is reaching the goal; side effects refine the model
        if outcome.completed:
            if learn and self.kb.operators[name].enabled:
                self.recovery.refine_on_success(self.label, name, args, before, observed)
            return None
        failure = check(self.kb, learned.goal_operator, args, before, observed, any_effect, reason)
        if failure is None:  # the root's effects all hold, yet the executor's goal was not met
            return Failure(FailureKind.MISSING_EFFECT, name, tuple(args), before, observed, observed, reason=reason)
        # an executor that stopped short failed, even where the world changed more than expected
        kind = FailureKind.MISSING_EFFECT if failure.kind is FailureKind.UNEXPECTED_EFFECT else failure.kind
        return replace(failure, kind=kind, operator=name)

    # --- saving and loading ---------------------------------------------------------

    def save(self, directory: Path) -> None:
        """What a written domain folder needs beyond its PDDL (:meth:`from_domain` reads it
        back): the learned executors, the transition log and the places actions worked in."""
        self.store.save(directory)
        self.models.save(directory / "transitions.json.gz")
        self.places.save(directory / "places.json")
