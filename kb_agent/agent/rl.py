"""RL executors for a gap (the paper's recovery): the MDP, the learner, knowledge-guided
exploration, and the greedy evaluation whose successful runs are the write-back's evidence.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from typing import Callable

import numpy as np

from kb_agent import seeds
from kb_agent.agent.action_models import TransitionLog
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.detector import Detector
from kb_agent.agent.encoding import Layout
from kb_agent.agent.executors import Cycles
from kb_agent.agent.mdp import ExecutorMDP
from kb_agent.agent.methods import LearningBudget, Method, make_learner
from kb_agent.agent.monitor import Failure
from kb_agent.agent.novel import is_new_action, new_entities, new_things
from kb_agent.agent.places import Places
from kb_agent.agent.reporter import QuietReporter
from kb_agent.agent.store import ExecutorStore
from kb_agent.agent.writeback import Evidence, root_operator
from kb_agent.kb import Atom, KnowledgeBase, walk
from kb_agent.learning import Learner, LearnResult



class ExecutorTrainer:
    """Trains executors with the method's learner on MDPs formed at failures."""

    def __init__(self, kb: KnowledgeBase, detector: Detector, method: Method, budget: LearningBudget,
                 log: TransitionLog | None, reporter: QuietReporter, seed: int, places: Places | None = None):
        self.kb, self.detector, self.method, self.budget = kb, detector, method, budget
        self.log, self.reporter, self.seed, self.places = log, reporter, seed, places

    def train(self, label: str, attempt: int, layout: Layout, tasks, env, previous: Learner | None,
              transfer: bool, weights: np.ndarray | None, stop: Callable[[int], bool] | None = None,
              refine: bool = False, hold: Callable | None = None,
              reach: Callable | None = None) -> tuple[Learner, LearnResult, ExecutorMDP]:
        """A learner trained on an MDP of ``tasks`` ((start, goal) pairs) until the threshold,
        the budget, or ``stop(steps)`` says a check closed the gap. With ``transfer`` it starts
        from ``previous``'s weights. ``refine``: ``previous`` is this executor, failed from a new
        state; it trains on from its weights, exploring from the agent's ``refine_epsilon``, not 1: from
        1, the random episodes of its first steps undo what it knew (measured:
        docs/decisions/evidence.md). ``hold``: the env actions held back in a state
        (the executor's ``Reserve``), as where it will run; ``reach`` carries a start's prefix out
        on a new map (:class:`ExecutorMDP`)."""
        seed = self.seed + attempt
        mdp = ExecutorMDP(copy.deepcopy(env), layout, self.detector, tasks, max_steps=self.budget.episode_steps,
                          seed=seed, return_share=self.budget.return_share, log=self.log, places=self.places,
                          new=new_things(self.kb, label), hold=hold, reach=reach)
        learner = make_learner(self.method, self.budget, layout.obs_dim, layout.goal_dim, layout.n_actions,
                               seed=seed, previous=previous if transfer or refine else None)
        if refine and "exploration_initial_eps" not in self.budget.overrides:
            learner.config = replace(learner.config, exploration_initial_eps=DEFAULTS.refine_epsilon)
        if refine and previous is not None and hasattr(learner, "take_replay"):
            learner.take_replay(previous)
        progress = self.reporter.learning(label, self.budget.total_steps)
        callback = progress if stop is None else (lambda p: progress(p) is not False and not stop(p.steps))
        try:
            result = learner.learn(mdp, callback=callback, exploration_weights=weights)
        finally:
            self.reporter.close_learning()
        return learner, result, mdp

    def evaluate(self, label: str, learner: Learner, mdp: ExecutorMDP, record) -> tuple[Evidence, float]:
        """Greedy evaluation of a learner that reached the threshold while exploring; while it
        falls short greedily and budget is left, it trains on with exploration at its floor,
        each round at least as long as the greedy test before it (and ``training_round`` steps). The
        greedy episodes count against the budget too: with a one-step goal that greedy runs
        keep missing, the window refills within a few hundred steps, and uncounted greedy
        rounds would run many times the budget. Each test draws new maps: trained on until
        the same maps pass, an executor meets new ones it cannot finish (both measured:
        docs/decisions/evidence.md)."""
        episodes, total = self.budget.evidence_episodes, self.budget.total_steps
        threshold = self.budget.success_threshold
        evidence, rate, tested = collect_evidence(learner, mdp, episodes, seed=self.seed, threshold=threshold)
        first = episodes
        spent = record.steps + tested
        while rate < threshold and spent < total:
            floor = learner.config.exploration_final_eps
            learner.config = replace(learner.config, total_steps=total - spent, exploration_initial_eps=floor,
                                     min_steps=min(max(DEFAULTS.training_round, tested), total - spent))
            more = learner.learn(mdp, callback=self.reporter.learning(label, learner.config.total_steps),
                                 exploration_weights=learner.exploration_weights)
            self.reporter.close_learning()
            record.steps += more.steps
            record.episodes += more.episodes
            record.wall_time += more.wall_time
            record.success_curve += [(record.steps - more.steps + s, v) for s, v in more.success_curve]
            evidence, rate, tested = collect_evidence(learner, mdp, episodes, seed=self.seed, first=first,
                                                      threshold=threshold)
            spent, first = spent + more.steps + tested, first + episodes
        return evidence, rate


def collect_evidence(learner: Learner, mdp: ExecutorMDP, episodes: int, seed: int, first: int = 0,
                     threshold: float | None = None) -> tuple[Evidence, float, int]:
    """Run the greedy policy for ``episodes`` episodes, the evidence stream's from ``first``
    on; successful runs (start, end) are the evidence for write-back. Returns it with the
    success rate (of the episodes run) and the env steps taken. With a ``threshold``, the
    test stops as soon as it cannot reach it (2 misses in 100 at 0.99): a test long enough
    to tell 0.99 from 0.95 costs a policy that is far from it no more than a short one."""
    evidence = Evidence()
    allowed = episodes if threshold is None else int((1.0 - threshold) * episodes + 1e-9)
    # from the true failure states only, on maps as they come, and the policy alone (with no
    # first try, stricter than where it is used, where the try comes first)
    (share, mdp.return_share), (maps, mdp.first_maps) = (mdp.return_share, 0.0), (mdp.first_maps, 0)
    try:
        successes, steps, run = _greedy_episodes(learner, mdp, episodes, seed, first, allowed, evidence)
    finally:
        mdp.return_share, mdp.first_maps = share, maps
    return evidence, successes / run, steps


def _greedy_episodes(learner: Learner, mdp: ExecutorMDP, episodes: int, seed: int, first: int, allowed: int,
                     evidence: Evidence) -> tuple[int, int, int]:
    """The greedy episodes of :func:`collect_evidence`: (successes, env steps, episodes run)."""
    successes = steps = run = 0
    for k in range(episodes):
        if run - successes > allowed:
            break
        run += 1
        obs, info = mdp.reset(seed=seeds.evidence_episode(seed, (first + k) % seeds.STAGE))
        start = info["state"]
        done, cycles = False, Cycles()  # as the executor runs it (executors.run_policy)
        while not done:  # the MDP's mask already holds back what did nothing in this state
            action = learner.act(obs, action_mask=cycles.mask(obs, info["action_mask"]), greedy=True)
            cycles.took(obs, action)
            obs, _, terminated, truncated, info = mdp.step(action)
            steps += 1
            done = terminated or truncated
        if info["is_success"]:
            successes += 1
            evidence.add(start, info["state"])
    return successes, steps, run


def exploration_weights(layout: Layout, kb: KnowledgeBase, boost: float = 5.0,
                        focus: set[str] = frozenset()) -> np.ndarray:
    """Knowledge-guided exploration: random actions favour what the diagnosis marked as new
    (actions in filled slots, actions that name a new entity) and what the failed operator
    itself involves (``focus``: its own actions, and actions on the entities it tests).

    Known actions that no operator uses keep their weight: those are the moves (forward,
    left, right), which no operator names because ``approach`` hides them, and which are
    what a novelty about *where* the agent stands needs (an action that works only at a
    distance, or only where there is room). Disfavoured, they become rare among random
    actions and a short solution of moves is seldom found (docs/decisions/evidence.md)."""
    new = new_entities(kb)
    weights = np.ones(layout.n_actions, dtype=np.float64)
    for i, action in enumerate(layout.actions):
        if action is not None and (is_new_action(kb, action, new) or action in focus):
            weights[i] = boost
    return weights


def focus(kb: KnowledgeBase, store: ExecutorStore, failure: Failure) -> set[str]:
    """The failed operator's own actions and those acting on the entities whose facts
    (predicates, not counts) it tests, e.g. ``approach X`` for an operator testing
    ``(facing X)``. A learned operator's policy names no actions ahead: the operator of the
    domain it supersedes (whose parameters it keeps) names them, its own env actions for
    the executor that learned to do more before them."""
    own: set[str] = set()
    for name in dict.fromkeys((failure.operator, root_operator(kb, failure.operator))):
        executor = store.get(name)
        own |= set(executor.actions(failure.args)) if executor is not None else set()
    op = kb.operators[failure.operator]
    entities = {a for node in walk(op.precondition.bind(op.binding(failure.args)))
                if isinstance(node, Atom) for a in node.args if a in kb.entities}
    return own | {a for a in kb.actions if set(a.split()[1:]) & entities}
