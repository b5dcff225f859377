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

from collections.abc import Mapping

import gymnasium as gym
import numpy as np

from kb_agent.learning.config import HERConfig
from kb_agent.learning.dqn import DQN
from kb_agent.learning.errors import LearnerConfigError
from kb_agent.learning.replay import HindsightReplayBuffer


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
                                     cfg.n_sampled_goal, cfg.goal_selection_strategy, self.rng,
                                     n_step=cfg.n_step, gamma=cfg.gamma, success_share=cfg.success_share)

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

    def _end_episode(self, success: bool) -> None:
        self.buffer.add_episode({name: np.asarray(values) for name, values in self._episode.items()}, success)
        self._episode = self._empty_episode()

    @staticmethod
    def _empty_episode() -> dict[str, list]:
        return {name: [] for name in ("observations", "next_observations", "desired_goals", "next_achieved_goals",
                                      "actions", "rewards", "terminated", "next_masks")}
