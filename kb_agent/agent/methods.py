"""The five methods of the paper and our own (``infogain``, the default), selectable by
name, and the learners they build.

``rapid_*`` plan with the KB and learn an executor only for a failed operator;
``her`` learns the whole task with HER and no planner. ``infogain`` meets an impasse
with experiments chosen for what they teach and plans with the action models they give
(:mod:`kb_agent.agent.inquiry`); RL (HER + transfer) only takes over when they run out. ``_tl`` methods start each new
executor from the previous executor's weights (transfer); the placeholder layout keeps the
shapes equal, so this is always possible.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from kb_agent.errors import KBAgentError

if TYPE_CHECKING:
    from kb_agent.learning import Learner


@dataclass(frozen=True)
class Method:
    name: str
    learner: str  # "dqn" | "her"
    transfer: bool
    planning: bool = True
    experiments: bool = False  # at an impasse, experiment and plan with action models before RL
    description: str = ""


METHODS: dict[str, Method] = {m.name: m for m in (
    Method("her", "her", transfer=True, planning=False,
           description="HER alone on the whole task, adapting its one policy to each novelty"),
    Method("rapid_dqn", "dqn", transfer=False, description="planning + DQN executors"),
    Method("rapid_dqn_tl", "dqn", transfer=True, description="planning + DQN executors with transfer"),
    Method("rapid_her", "her", transfer=False, description="planning + HER executors"),
    Method("rapid_her_tl", "her", transfer=True, description="planning + HER executors with transfer (the paper's)"),
    Method("infogain", "her", transfer=True, experiments=True,
           description="planning + experiments chosen by expected information gain, RL (HER+TL) only after them"),
)}
DEFAULT_METHOD = "infogain"


def get_method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise KBAgentError(f"unknown method {name!r}; expected one of {', '.join(METHODS)}") from None


@dataclass(frozen=True)
class LearningBudget:
    """What every method gets, so comparisons are fair: the same budget and stop rule."""

    total_steps: int = 60_000
    success_threshold: float = 0.99
    success_window: int = 100
    episode_steps: int = 40  # steps per learning episode (the MDP's step limit)
    exploration_boost: float = 5.0  # weight of new actions in random exploration (1 = uniform)
    # share of learning episodes started from a state reached before, favouring states of
    # intermediate difficulty (Go-Explore's return + a reverse curriculum); 0 turns it off
    return_share: float = 0.5
    # learn action models from every transition and let the planner close a gap with them
    # (beyond the paper); RL stops as soon as a plan with them exists. False: the paper's way
    action_models: bool = True
    experiment_steps: int = 1_500  # env steps an impasse may spend on experiments before RL takes over
    model_check_first: int = 1_000  # env steps of RL before the first plan check on new evidence
    model_check_every: int = 20_000  # env steps between plan checks, besides new evidence
    # greedy episodes that test a learned executor and give its evidence: at 0.99, 99 of 100
    # (30 of 30 passed an executor that then failed on 5 of 100 maps 1 time in 5)
    evidence_episodes: int = 100
    overrides: dict[str, Any] = field(default_factory=dict)  # any other DQNConfig / HERConfig field

    def __post_init__(self) -> None:
        positive = ("total_steps", "success_window", "episode_steps", "model_check_first", "model_check_every",
                    "evidence_episodes", "experiment_steps")
        for name in positive:  # a bool is an int to Python, not a step count to anyone
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise KBAgentError(f"budget {name} must be an integer >= 1, got {value!r}")
        for name in ("success_threshold", "return_share"):
            value = getattr(self, name)
            if not _number(value):
                raise KBAgentError(f"budget {name} must be a number in [0, 1], got {value!r}")
            if not 0.0 <= value <= 1.0:
                raise KBAgentError(f"budget {name} must be in [0, 1], got {value!r}")
        if not _number(self.exploration_boost) or not 0 < self.exploration_boost < math.inf:
            raise KBAgentError(f"budget exploration_boost must be a finite number > 0, got {self.exploration_boost!r}")
        if not isinstance(self.action_models, bool):
            raise KBAgentError(f"budget action_models must be true or false, got {self.action_models!r}")


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


# The executors' learner settings, the same for every method (each may be overridden through
# LearningBudget.overrides); the rest are DQNConfig's / HERConfig's defaults.
EXECUTOR_SETTINGS: dict[str, Any] = dict(exploration_steps=2_000, learning_starts=200, train_freq=1,
                                         target_update_interval=100, exploration_final_eps=0.02,
                                         hidden_sizes=(128, 128))


# HER's own settings for the executors. One hindsight goal per real one (k = 1; HER's paper
# and HERConfig use 4): an executor's hindsight goals are everything an episode changed, so
# with k = 4 the one goal that matters is a fifth of each batch. Half of each batch replays
# the episodes that reached the real goal (success_share), so a goal found rarely is not
# drowned by the hindsight ones. Measured: docs/decisions/evidence.md.
HER_SETTINGS: dict[str, Any] = dict(n_sampled_goal=1, success_share=0.5)


def make_learner(method: Method, budget: LearningBudget, obs_dim: int, goal_dim: int, n_actions: int,
                 seed: int, previous: Learner | None = None) -> Learner:
    """A fresh learner for ``method``, initialised from ``previous``'s weights when given (the
    caller decides: transfer, or an executor trained on)."""
    from kb_agent.learning import DQN, HER, DQNConfig, HERConfig

    common = dict(total_steps=budget.total_steps, success_threshold=budget.success_threshold,
                  success_window=budget.success_window, seed=seed, **EXECUTOR_SETTINGS)
    common.update(budget.overrides)
    if method.learner == "her":
        learner = HER(HERConfig(**(HER_SETTINGS | common)), obs_dim=obs_dim, goal_dim=goal_dim, n_actions=n_actions)
    else:  # the paper's DQN baseline sees the observation only: one executor, one goal
        learner = DQN(DQNConfig(**common), obs_dim=obs_dim, n_actions=n_actions)
    if previous is not None and type(previous) is type(learner):
        learner.load_state_dict(previous.state_dict())
    return learner


__all__ = ["DEFAULT_METHOD", "EXECUTOR_SETTINGS", "HER_SETTINGS", "LearningBudget", "METHODS", "Method", "get_method",
           "make_learner"]
