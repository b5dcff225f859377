"""Hindsight Experience Replay over double DQN: the learner of RAPid-Learn+HER.

HER (Andrychowicz et al. 2017) learns a goal-conditioned Q(s, a, g) whose input is
concat(observation, desired_goal). A failed episode still teaches something: it reached
other goals. So each stored transition is also replayed with goals achieved *later in the
same episode* (the "future" strategy), its reward recomputed by the env's pure
`compute_reward(achieved_goal, desired_goal, info)`: 0 where the goal holds, -1 otherwise
(the paper's relaxed reward). It is called on whole batches with `info={}`, since that reward
depends on the goals alone; success under a relabelled goal ends that goal's episode, as the
env ends an episode on reaching the real goal.

With k relabelled goals per real one, a share k/(k+1) of every batch is relabelled.
Relabelling happens when a batch is sampled: the same distribution as storing k relabelled
copies of each transition, in a fifth of the memory (k = 4).

Everything else (acting, masks, the double Q target, the stop rule, checkpoints) is DQN's.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import gymnasium as gym
import numpy as np

from kb_agent.learning.config import HERConfig
from kb_agent.learning.dqn import DQN, Batch
from kb_agent.learning.errors import LearnerConfigError

RewardFn = Callable[[np.ndarray, np.ndarray, dict], np.ndarray]


class HindsightReplayBuffer:
    """A ring of whole episodes' transitions; `sample` relabels goals with achieved ones.

    Each slot remembers how many transitions of its episode remain from it (itself included),
    so a "future" goal is one slot `offset < remaining` ahead. The ring overwrites an old
    episode from its start, so the slots still there are always a suffix of their episode
    and every future goal they point to is still stored.
    """

    def __init__(self, capacity: int, obs_dim: int, goal_dim: int, n_actions: int,
                 n_sampled_goal: int, strategy: str, rng: np.random.Generator):
        self.capacity, self.rng, self.strategy = capacity, rng, strategy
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
        self.pos = self.size = 0

    def __len__(self) -> int:
        return self.size

    def add_episode(self, episode: dict[str, np.ndarray]) -> None:
        """Store a finished episode: arrays named like this buffer's fields, time first."""
        length = len(episode["actions"])
        if length == 0:
            return
        if length > self.capacity:
            raise LearnerConfigError(f"an episode of {length} steps does not fit a buffer of {self.capacity}")
        slots = (self.pos + np.arange(length)) % self.capacity
        for name, values in episode.items():
            getattr(self, name)[slots] = values
        self.remaining[slots] = np.arange(length, 0, -1)
        self.pos = int((self.pos + length) % self.capacity)
        self.size = min(self.size + length, self.capacity)

    def sample(self, batch_size: int) -> Batch:
        """Uniform transitions, a share k/(k+1) of them with a hindsight goal and its reward."""
        if self.compute_reward is None:
            raise RuntimeError("HindsightReplayBuffer.compute_reward is not set")  # a bug, not user input
        idx = self.rng.integers(0, self.size, batch_size)
        goals = self.desired_goals[idx]
        rewards, terminated = self.rewards[idx], self.terminated[idx]
        relabel = np.flatnonzero(self.rng.random(batch_size) < self.relabel_share)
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
        inputs = np.concatenate([self.observations[idx], goals], axis=1)
        next_inputs = np.concatenate([self.next_observations[idx], goals], axis=1)
        return Batch(inputs, self.actions[idx], rewards, next_inputs, terminated, self.next_masks[idx])


class HER(DQN):
    """A goal-conditioned double DQN trained with hindsight relabelling of its replay."""

    config_class = HERConfig

    def __init__(self, config: HERConfig, obs_dim: int, goal_dim: int, n_actions: int):
        if int(goal_dim) != goal_dim or goal_dim < 1:
            raise LearnerConfigError(f"HER needs a goal: goal_dim must be an integer >= 1, got {goal_dim!r}")
        super().__init__(config, obs_dim=obs_dim, n_actions=n_actions, goal_dim=goal_dim)
        self._episode: dict[str, list] = self._empty_episode()

    def _make_buffer(self) -> HindsightReplayBuffer:
        cfg = self.config
        return HindsightReplayBuffer(cfg.buffer_size, self.obs_dim, self.goal_dim, self.n_actions,
                                     cfg.n_sampled_goal, cfg.goal_selection_strategy, self.rng)

    def _begin(self, env: gym.Env) -> None:
        compute_reward = getattr(env.unwrapped, "compute_reward", None)
        if not callable(compute_reward):
            raise LearnerConfigError(f"HER needs env.unwrapped.compute_reward(achieved_goal, desired_goal, info); "
                                     f"{type(env.unwrapped).__name__} has none")
        self.buffer.compute_reward = compute_reward
        self._episode = self._empty_episode()  # an episode cut short by the last learn call is dropped

    def _store(self, obs: Mapping, action: int, reward: float, next_obs: Mapping, terminated: bool,
               info: Mapping) -> None:
        # Copies: an env may hand out the same array object again, changed in place.
        episode = self._episode
        episode["observations"].append(np.array(obs["observation"], np.float32).reshape(-1))
        episode["next_observations"].append(np.array(next_obs["observation"], np.float32).reshape(-1))
        episode["desired_goals"].append(np.array(obs["desired_goal"], np.float32).reshape(-1))
        episode["next_achieved_goals"].append(np.array(next_obs["achieved_goal"], np.float32).reshape(-1))
        episode["actions"].append(action)
        episode["rewards"].append(reward)
        episode["terminated"].append(terminated)
        mask = info.get("action_mask")
        episode["next_masks"].append(np.ones(self.n_actions, bool) if mask is None else np.array(mask, bool))

    def _end_episode(self) -> None:
        self.buffer.add_episode({name: np.asarray(values) for name, values in self._episode.items()})
        self._episode = self._empty_episode()

    @staticmethod
    def _empty_episode() -> dict[str, list]:
        return {name: [] for name in ("observations", "next_observations", "desired_goals", "next_achieved_goals",
                                      "actions", "rewards", "terminated", "next_masks")}
