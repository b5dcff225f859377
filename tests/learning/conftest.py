"""Small envs and configs shared by the learner tests."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from kb_agent.learning.config import DQNConfig


class ChainEnv(gym.Env):
    """Walk right along a chain of `length` cells to its end (a fixed goal: no goal input needed).

    Actions: 0 left, 1 right, 2 stay. "left" is masked at the left end, to exercise masks.
    """

    def __init__(self, length: int = 6, max_steps: int = 15):
        self.length, self.max_steps = length, max_steps
        cells = gym.spaces.Box(0.0, 1.0, (length,), np.float32)
        self.observation_space = gym.spaces.Dict({"observation": cells, "achieved_goal": cells,
                                                  "desired_goal": cells})
        self.action_space = gym.spaces.Discrete(3)
        self.position = self.steps = 0

    def compute_reward(self, achieved_goal, desired_goal, info=None):
        return -np.any(np.asarray(achieved_goal) != np.asarray(desired_goal), axis=-1).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.position = self.steps = 0
        return self._obs(), self._info()

    def step(self, action):
        assert self._info()["action_mask"][action], f"masked action {action} taken at {self.position}"
        self.position = int(np.clip(self.position + {0: -1, 1: 1, 2: 0}[int(action)], 0, self.length - 1))
        self.steps += 1
        success = self.position == self.length - 1
        truncated = not success and self.steps >= self.max_steps
        return self._obs(), 0.0 if success else -1.0, success, truncated, self._info()

    def _obs(self):
        cells = np.eye(self.length, dtype=np.float32)
        return {"observation": cells[self.position], "achieved_goal": cells[self.position],
                "desired_goal": cells[-1]}

    def _info(self):
        return {"is_success": self.position == self.length - 1,
                "action_mask": np.array([self.position > 0, True, True])}


class RecordingEnv(gym.Wrapper):
    """Records every action and mask of the wrapped env; masks a random subset each step."""

    def __init__(self, env: gym.Env, seed: int = 0, random_masks: bool = True):
        super().__init__(env)
        self.rng = np.random.default_rng(seed)
        self.random_masks = random_masks
        self.actions: list[int] = []
        self.masks: list[np.ndarray] = []

    def _masked(self, info):
        info = dict(info)
        if self.random_masks:
            mask = self.rng.random(self.action_space.n) < 0.5
            mask[self.rng.integers(self.action_space.n)] = True
            info["action_mask"] = mask
        self._mask = info["action_mask"]
        return info

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return obs, self._masked(info)

    def step(self, action):
        self.actions.append(int(action))
        self.masks.append(self._mask)
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._masked(info)


@pytest.fixture
def chain_env() -> ChainEnv:
    return ChainEnv()


@pytest.fixture
def record():
    """Wrap an env so it records actions and masks (random masks unless told otherwise)."""
    return RecordingEnv


@pytest.fixture
def fast_config():
    """Build a config for seconds-long test runs: fast_config(DQNConfig | HERConfig, **overrides)."""

    def build(config_class=DQNConfig, **overrides):
        values = dict(total_steps=3_000, hidden_sizes=(64,), learning_starts=200, batch_size=64,
                      train_freq=2, target_update_interval=200, exploration_fraction=0.3,
                      exploration_final_eps=0.02, success_window=20, success_threshold=0.95, seed=0)
        values.update(overrides)
        return config_class(**values)

    return build
