"""How recovery learns: knowledge-guided exploration, the evidence for write-back, goals.

Helpers of :mod:`kb_agent.agent.agent`, kept apart so the loop reads top to bottom.
"""

from __future__ import annotations

import itertools
import re

import numpy as np

from kb_agent.agent.detector import Detector
from kb_agent.agent.encoding import Goal, Layout
from kb_agent.agent.executors import DeadEnds
from kb_agent.agent.mdp import ExecutorMDP
from kb_agent.agent.monitor import Failure
from kb_agent.agent.writeback import Evidence
from kb_agent.errors import KBAgentError
from kb_agent.kb import Atom, Compare, FluentRef, KnowledgeBase, Num, Operator, State, conjuncts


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


def exploration_weights(layout: Layout, kb: KnowledgeBase, boost: float = 5.0,
                        focus: set[str] = frozenset(), used: set[str] = frozenset()) -> np.ndarray:
    """Knowledge-guided exploration: random actions favour what the diagnosis marked as new
    (actions in filled slots, actions that name a new entity) and what the failed operator
    itself involves (``focus``: its own actions, and actions on the entities it tests), and
    disfavour known actions that no operator of the KB uses (``used`` lists those that are)."""
    new_entities = {e for e, ent in kb.entities.items() if ent.provenance != "initial"}
    weights = np.ones(layout.n_actions, dtype=np.float64)
    for i, action in enumerate(layout.actions):
        if action is None:
            continue
        words = set(action.split())
        if kb.actions.get(action, "initial") != "initial" or words & new_entities or action in focus:
            weights[i] = boost
        elif used and action not in used:
            weights[i] = 1.0 / boost
    return weights


def template_match(template: str, action: str) -> dict[str, str] | None:
    """The parameter values under which a template such as ``approach {to}`` names an env
    action (``{"to": "tree"}``), or None when it does not."""
    pattern = re.sub(r"\\\{([^}]*)\\\}", r"(?P<\1>\\S+)", re.escape(template))
    match = re.fullmatch(pattern, action)
    return None if match is None else match.groupdict()


def fits(template: str, action: str) -> bool:
    """Whether an env action name is an instance of a template such as ``approach {to}``."""
    return template_match(template, action) is not None


def groundings(op: Operator, template: str, action: str, context: list[str]):
    """Arguments of ``op`` under which ``template`` names ``action``: parameters the template
    shows are read off the action, the others range over ``context``."""
    shown = template_match(template, action)
    if shown is None:
        return
    names = [name.lstrip("?") for name in op.param_names]
    free = [n for n in names if n not in shown]
    for values in itertools.product(context, repeat=len(free)):
        binding = {**shown, **dict(zip(free, values))}
        yield tuple(binding[n] for n in names)


def collect_evidence(learner, mdp: ExecutorMDP, episodes: int, seed: int) -> tuple[Evidence, float]:
    """Run the greedy policy; successful runs (start, end) are the evidence for write-back."""
    evidence = Evidence()
    successes = 0
    share, mdp.return_share = mdp.return_share, 0.0  # evaluate from the true failure states only
    for k in range(episodes):
        obs, info = mdp.reset(seed=10_000 + seed * 1000 + k)
        start = info["state"]
        done, dead_ends = False, DeadEnds()
        while not done:
            state = info["state"]
            action = learner.act(obs, action_mask=dead_ends.mask(state, info["action_mask"]), greedy=True)
            obs, _, terminated, truncated, info = mdp.step(action)
            if not info["world"]["action_effect"]:
                dead_ends.add(state, action)
            done = terminated or truncated
        if info["is_success"]:
            successes += 1
            evidence.add(start, info["state"])
    mdp.return_share = share
    return evidence, successes / episodes


def gain(kb: KnowledgeBase, root: str, failure: Failure, detector: Detector) -> str | None:
    """What the operator is for: the entity whose inventory it grows (for its name)."""
    expected = kb.apply(root, failure.args, failure.before)
    for ref, value in sorted(expected.values.items(), key=lambda item: str(item[0])):
        old = failure.before.values.get(ref)
        if ref.fluent == detector.names.inventory and old is not None and value > old:
            return ref.args[0]
    return None
