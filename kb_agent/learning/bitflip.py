"""The HER paper's bit-flipping env: the standard check that hindsight relabelling works.

State and goal are n random bits; action i flips bit i; the reward is 0 when every bit
matches the goal and -1 otherwise; an episode lasts at most n steps (enough to flip every
wrong bit). The reward is so sparse that plain DQN, which almost never sees a 0, fails beyond
about n = 13-15, while DQN+HER succeeds up to n = 50 (Andrychowicz et al. 2017, section 4.1).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


def compute_reward(achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> np.ndarray:
    """0.0 where every bit of the achieved goal matches the desired one, -1.0 elsewhere.

    Pure and vectorized over leading axes: goals of shape (n,) give a scalar, (B, n) give (B,).

    >>> compute_reward(np.array([[0, 1], [1, 1]]), np.array([[0, 1], [0, 1]]))
    array([ 0., -1.], dtype=float32)
    """
    mismatch = np.any(np.asarray(achieved_goal) != np.asarray(desired_goal), axis=-1)
    return np.where(mismatch, np.float32(-1.0), np.float32(0.0))


class BitFlipEnv(gym.Env):
    """n bits to turn into a goal pattern, one flip per step (goal-conditioned Dict observations)."""

    metadata = {"render_modes": []}

    def __init__(self, n_bits: int, max_steps: int | None = None):
        if n_bits < 1:
            raise ValueError(f"n_bits must be >= 1, got {n_bits}")
        self.n_bits = n_bits
        self.max_steps = n_bits if max_steps is None else max_steps
        bits = gym.spaces.Box(0.0, 1.0, (n_bits,), np.float32)
        self.observation_space = gym.spaces.Dict({"observation": bits, "achieved_goal": bits, "desired_goal": bits})
        self.action_space = gym.spaces.Discrete(n_bits)
        self._mask = np.ones(n_bits, dtype=np.bool_)
        self._state = np.zeros(n_bits, np.float32)
        self._goal = np.zeros(n_bits, np.float32)
        self._steps = 0

    def compute_reward(self, achieved_goal: np.ndarray, desired_goal: np.ndarray, info: Any = None) -> np.ndarray:
        """The relaxed HER reward, for one goal or a batch (see the module-level function)."""
        return compute_reward(achieved_goal, desired_goal, info)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._state = self.np_random.integers(0, 2, self.n_bits).astype(np.float32)
        # A goal equal to the start would be a free success: draw until it differs.
        self._goal = self._state
        while np.array_equal(self._goal, self._state):
            self._goal = self.np_random.integers(0, 2, self.n_bits).astype(np.float32)
        self._steps = 0
        return self._observation(), self._info()

    def step(self, action: int):
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not one of the {self.n_bits} bit flips")
        self._state = self._state.copy()
        self._state[action] = 1.0 - self._state[action]
        self._steps += 1
        reward = float(compute_reward(self._state, self._goal))
        terminated = reward == 0.0
        truncated = not terminated and self._steps >= self.max_steps
        return self._observation(), reward, terminated, truncated, self._info()

    def _observation(self) -> dict[str, np.ndarray]:
        return {"observation": self._state.copy(), "achieved_goal": self._state.copy(),
                "desired_goal": self._goal.copy()}

    def _info(self) -> dict[str, Any]:
        return {"is_success": bool(np.array_equal(self._state, self._goal)), "action_mask": self._mask.copy()}
