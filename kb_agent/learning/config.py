"""Hyper-parameters of the learners: one documented dataclass per learner, validated on creation.

Importing this module does not load torch, so experiments can build and print configs cheaply.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import NoReturn

from kb_agent.learning.errors import LearnerConfigError

GOAL_SELECTION_STRATEGIES = ("future", "final")


@dataclass(frozen=True)
class DQNConfig:
    """Settings of a double DQN learner: optimisation, replay, exploration, budget and stop rule."""

    learning_rate: float = 1e-3
    """Adam step size."""
    gamma: float = 0.99
    """Discount factor; with the relaxed 0/-1 reward, Q values lie in [-1/(1-gamma), 0]."""
    buffer_size: int = 100_000
    """Transitions the replay buffer keeps; the oldest are overwritten first."""
    success_share: float = 0.0
    """Share of each batch drawn from the episodes that reached their goal (in HER, with that
    goal) rather than uniformly (0). A chain found 13 times in 500 episodes is a few hundred
    of 20,000 stored transitions; drawn uniformly, the greedy policy never learned it."""
    batch_size: int = 128
    """Transitions per gradient step."""
    learning_starts: int = 500
    """Environment steps taken before the first gradient step (the buffer fills first)."""
    train_freq: int = 4
    """Environment steps between two training phases."""
    gradient_steps: int = 1
    """Gradient steps per training phase."""
    target_update_interval: int = 500
    """Environment steps between two updates of the target network."""
    tau: float = 1.0
    """Weight of the online network in a target update: 1.0 copies it, smaller values average."""
    exploration_initial_eps: float = 1.0
    """Probability of a random action at the first step."""
    exploration_final_eps: float = 0.05
    """Probability of a random action once the schedule has decayed."""
    exploration_fraction: float = 0.2
    """Share of `total_steps` over which epsilon decays linearly from initial to final ..."""
    exploration_steps: int = 0
    """... or, when above 0, this many steps, whatever the budget: a schedule set by the
    budget makes the steps to a threshold grow with the budget."""
    hidden_sizes: tuple[int, ...] = (256, 256)
    """Widths of the Q network's hidden layers (ReLU MLP)."""
    double_q: bool = True
    """Pick the next action with the online network and value it with the target (van Hasselt)."""
    max_grad_norm: float = 10.0
    """Gradients are clipped to this global norm."""
    total_steps: int = 100_000
    """Budget: environment steps one `learn` call may use."""
    success_threshold: float = 0.99
    """Learning stops once the success rate over the window reaches this ..."""
    success_window: int = 100
    """... measured over this many most recent episodes (and at least this many seen) ..."""
    min_steps: int = 0
    """... and not before this many steps of the call: training on after a greedy test fell
    short must not stop on a window that a one-step goal refills in 100 steps."""
    device: str = "cpu"
    """"cpu" or "cuda"; "cuda" falls back to the CPU, with a warning, where no GPU is present."""
    num_threads: int = 1
    """Torch threads while learning (0 leaves torch's setting). Small MLPs are fastest on one:
    measured on 2 cores, two threads made a gradient step ten times slower."""
    seed: int = 0
    """Seeds the network initialisation, replay sampling, exploration and the env's first reset."""

    def __post_init__(self) -> None:
        # Tuples survive a checkpoint's weights_only load; lists from YAML or JSON become tuples.
        try:
            object.__setattr__(self, "hidden_sizes", tuple(int(h) for h in self.hidden_sizes))
        except (TypeError, ValueError):
            self._fail("hidden_sizes", "a sequence of layer widths")
        self._check()

    def _fail(self, name: str, expected: str) -> NoReturn:
        raise LearnerConfigError(f"{type(self).__name__}.{name} must be {expected}, got {getattr(self, name)!r}")

    def _check(self) -> None:
        for name in ("learning_rate", "buffer_size", "batch_size", "train_freq", "gradient_steps",
                     "target_update_interval", "total_steps", "success_window", "max_grad_norm"):
            if not getattr(self, name) > 0:
                self._fail(name, "> 0")
        for name in ("gamma", "exploration_initial_eps", "exploration_final_eps", "exploration_fraction",
                     "success_threshold"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                self._fail(name, "in [0, 1]")
        if not 0.0 < self.tau <= 1.0:
            self._fail("tau", "in (0, 1]")
        if not 0.0 <= self.success_share < 1.0:
            self._fail("success_share", "in [0, 1)")
        for name in ("learning_starts", "num_threads", "exploration_steps", "min_steps"):
            if getattr(self, name) < 0:
                self._fail(name, ">= 0")
        if not self.hidden_sizes or min(self.hidden_sizes) < 1:
            self._fail("hidden_sizes", "one or more positive layer widths")
        if self.device not in ("cpu", "cuda") and not self.device.startswith("cuda:"):
            self._fail("device", "'cpu' or 'cuda'")

    @classmethod
    def from_dict(cls, values: dict) -> "DQNConfig":
        """Build a config from plain values (a checkpoint's or a run file's), naming unknown keys."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise LearnerConfigError(f"unknown {cls.__name__} setting(s): {', '.join(unknown)}")
        return cls(**values)


@dataclass(frozen=True)
class HERConfig(DQNConfig):
    """Settings of a goal-conditioned DQN with hindsight experience replay (Andrychowicz et al. 2017)."""

    n_sampled_goal: int = 4
    """k: relabelled goals per real one, so a share k/(k+1) of each batch is relabelled."""
    goal_selection_strategy: str = "future"
    """Where relabelled goals come from: "future" (a goal achieved later in the same episode,
    the paper's best) or "final" (the goal achieved at the episode's end)."""
    n_step: int = 1
    """Transitions of the same episode one target sums before it bootstraps (1: plain HER)."""

    def _check(self) -> None:
        super()._check()
        if self.n_sampled_goal < 0:
            self._fail("n_sampled_goal", ">= 0")
        if self.n_step < 1:
            self._fail("n_step", ">= 1")
        if self.goal_selection_strategy not in GOAL_SELECTION_STRATEGIES:
            self._fail("goal_selection_strategy", "one of " + ", ".join(GOAL_SELECTION_STRATEGIES))
