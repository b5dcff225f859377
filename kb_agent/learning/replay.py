"""Replay buffers: a uniform ring for DQN, and one of whole episodes that relabels goals for HER.

Both are preallocated numpy rings; a sampled :class:`Batch` is what one gradient step takes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kb_agent.learning.errors import LearnerConfigError

RewardFn = Callable[[np.ndarray, np.ndarray, dict], np.ndarray]


@dataclass
class Batch:
    """Transitions sampled for one gradient step, as numpy arrays with the batch first."""

    inputs: np.ndarray       # (B, input_dim) float32
    actions: np.ndarray      # (B,) int64
    rewards: np.ndarray      # (B,) float32
    next_inputs: np.ndarray  # (B, input_dim) float32
    terminated: np.ndarray   # (B,) float32: 1.0 where s' ends the episode (no bootstrap)
    next_masks: np.ndarray   # (B, n_actions) bool: the actions allowed in s'
    # (B,) float32: the discount of the bootstrap from s', gamma ** (steps the return spans);
    # None: one step, the learner's gamma
    discounts: np.ndarray | None = None


class ReplayBuffer:
    """A fixed-size ring of transitions in preallocated numpy arrays, sampled uniformly."""

    def __init__(self, capacity: int, input_dim: int, n_actions: int, rng: np.random.Generator,
                 success_share: float = 0.0):
        self.capacity, self.rng, self.success_share = capacity, rng, success_share
        self.inputs = np.zeros((capacity, input_dim), np.float32)
        self.next_inputs = np.zeros((capacity, input_dim), np.float32)
        self.actions = np.zeros(capacity, np.int64)
        self.rewards = np.zeros(capacity, np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.next_masks = np.ones((capacity, n_actions), bool)
        self.succeeded = np.zeros(capacity, bool)  # the slot's episode reached its goal
        self.pos = self.size = self.episode_length = 0

    def __len__(self) -> int:
        return self.size

    def add(self, x: np.ndarray, action: int, reward: float, next_x: np.ndarray, terminated: bool,
            next_mask: np.ndarray | None) -> None:
        i = self.pos
        self.inputs[i], self.next_inputs[i] = x, next_x
        self.actions[i], self.rewards[i], self.terminated[i] = action, reward, terminated
        self.next_masks[i], self.succeeded[i] = (True if next_mask is None else next_mask), False
        self.pos = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)
        self.episode_length += 1

    def end_episode(self, success: bool) -> None:
        """The transitions added since the last call (or since ``learn`` began) are one episode,
        which reached its goal or not; the slots of a success are marked (as many as the ring
        still holds)."""
        length = min(self.episode_length, self.capacity)
        if success and length:
            self.succeeded[(self.pos - 1 - np.arange(length)) % self.capacity] = True
        self.episode_length = 0

    def sample(self, batch_size: int) -> Batch:
        idx = self.rng.integers(0, self.size, batch_size)
        _successes_first(self, idx)
        return Batch(self.inputs[idx], self.actions[idx], self.rewards[idx], self.next_inputs[idx],
                     self.terminated[idx], self.next_masks[idx])


class HindsightReplayBuffer:
    """A ring of whole episodes' transitions; `sample` relabels goals with achieved ones.

    Each slot remembers how many transitions of its episode remain from it (itself included),
    so a "future" goal is one slot `offset < remaining` ahead. The ring overwrites an old
    episode from its start, so the slots still there are always a suffix of their episode
    and every future goal they point to is still stored.
    """

    def __init__(self, capacity: int, obs_dim: int, goal_dim: int, n_actions: int,
                 n_sampled_goal: int, strategy: str, rng: np.random.Generator, n_step: int = 1,
                 gamma: float = 0.99, success_share: float = 0.0):
        self.capacity, self.rng, self.strategy = capacity, rng, strategy
        self.n_step, self.gamma, self.success_share = n_step, gamma, success_share
        self.relabel_share = n_sampled_goal / (n_sampled_goal + 1)
        self.compute_reward: RewardFn | None = None
        self.observations = np.zeros((capacity, obs_dim), np.float32)
        self.next_observations = np.zeros((capacity, obs_dim), np.float32)
        self.desired_goals = np.zeros((capacity, goal_dim), np.float32)
        self.next_achieved_goals = np.zeros((capacity, goal_dim), np.float32)
        self.actions = np.zeros(capacity, np.int64)
        self.rewards = np.zeros(capacity, np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.next_masks = np.ones((capacity, n_actions), bool)
        self.remaining = np.zeros(capacity, np.int64)
        self.succeeded = np.zeros(capacity, bool)  # the slot's episode reached its real goal
        self.pos = self.size = 0

    def __len__(self) -> int:
        return self.size

    def add_episode(self, episode: dict[str, np.ndarray], success: bool = False) -> None:
        """Store a finished episode: arrays named like this buffer's fields, time first, and
        whether it reached its real goal."""
        length = len(episode["actions"])
        if length == 0:
            return
        if length > self.capacity:
            raise LearnerConfigError(f"an episode of {length} steps does not fit a buffer of {self.capacity}")
        slots = (self.pos + np.arange(length)) % self.capacity
        for name, values in episode.items():
            getattr(self, name)[slots] = values
        self.remaining[slots] = np.arange(length, 0, -1)
        self.succeeded[slots] = success
        self.pos = int((self.pos + length) % self.capacity)
        self.size = min(self.size + length, self.capacity)

    def sample(self, batch_size: int) -> Batch:
        """Uniform transitions, a share k/(k+1) of them with a hindsight goal and its reward;
        with ``success_share``, that share of the batch first, from successful episodes."""
        if self.compute_reward is None:
            raise RuntimeError("HindsightReplayBuffer.compute_reward is not set")  # a bug, not user input
        idx = self.rng.integers(0, self.size, batch_size)
        kept = _successes_first(self, idx)  # drawn from a success, with its real goal
        goals = self.desired_goals[idx]
        rewards, terminated = self.rewards[idx], self.terminated[idx]
        relabelled = (self.rng.random(batch_size) < self.relabel_share) & ~kept
        relabel = np.flatnonzero(relabelled)
        if relabel.size:
            remaining = self.remaining[idx[relabel]]
            if self.strategy == "future":
                offset = (self.rng.random(relabel.size) * remaining).astype(np.int64)
            else:  # "final"
                offset = remaining - 1
            goal_slots = (idx[relabel] + offset) % self.capacity
            goals[relabel] = self.next_achieved_goals[goal_slots]
            new_rewards = np.asarray(self.compute_reward(self.next_achieved_goals[idx[relabel]], goals[relabel], {}),
                                     np.float32).reshape(-1)
            rewards[relabel] = new_rewards
            # Reaching the relabelled goal ends that goal's episode, as reaching the real one does.
            terminated[relabel] = new_rewards == 0.0
        last, discounts = idx, None
        if self.n_step > 1:
            rewards, terminated, last, discounts = self._n_step(idx, goals, relabelled, rewards, terminated)
        inputs = np.concatenate([self.observations[idx], goals], axis=1)
        next_inputs = np.concatenate([self.next_observations[last], goals], axis=1)
        return Batch(inputs, self.actions[idx], rewards, next_inputs, terminated, self.next_masks[last], discounts)

    def _n_step(self, idx: np.ndarray, goals: np.ndarray, relabelled: np.ndarray, rewards: np.ndarray,
                terminated: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Returns over up to ``n_step`` transitions of the same episode under each sampled
        goal: the discounted rewards until the goal is reached, the episode ends or n steps
        pass, and the slot whose next state the target bootstraps from (with gamma ** steps).
        A sparse reward's chain of k steps is learned up to n times faster; the bias of n-step returns on exploratory data is what n-step HER
        (Yang et al. 2021) accepts for that speed."""
        total, done = rewards.astype(np.float32), terminated.astype(bool)
        last, discounts = idx.copy(), np.full(len(idx), self.gamma, np.float32)
        remaining = self.remaining[idx]
        for j in range(1, self.n_step):
            slot = (idx + j) % self.capacity
            going = ~done & (j < remaining)
            if not going.any():
                break
            achieved = self.next_achieved_goals[slot[going]]
            fresh = np.asarray(self.compute_reward(achieved, goals[going], {}), np.float32).reshape(-1)
            reward = np.where(relabelled[going], fresh, self.rewards[slot[going]])
            ends = np.where(relabelled[going], fresh == 0.0, self.terminated[slot[going]] > 0.5)
            total[going] += discounts[going] * reward
            last[going] = slot[going]
            discounts[going] *= self.gamma
            done[going] = ends
        return total, done.astype(np.float32), last, discounts


def _successes_first(buffer: ReplayBuffer | HindsightReplayBuffer, idx: np.ndarray) -> np.ndarray:
    """Redraw a ``success_share`` of the rows of ``idx`` (in place) from the slots of
    successful episodes, when there are any; the mask of the rows redrawn."""
    kept = np.zeros(len(idx), bool)
    if buffer.success_share > 0:
        successes = np.flatnonzero(buffer.succeeded[:buffer.size])
        if successes.size:
            kept = buffer.rng.random(len(idx)) < buffer.success_share
            idx[kept] = buffer.rng.choice(successes, int(kept.sum()))
    return kept
