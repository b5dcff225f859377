"""What the agent needs of a learner, whichever algorithm it is (importing this loads no torch)."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from typing import Any, Protocol

import numpy as np

from kb_agent.learning.config import DQNConfig
from kb_agent.learning.progress import LearnResult, Progress


class Learner(Protocol):
    """A goal-conditioned (or plain) value learner over the agent's slot layout: DQN or HER."""

    config: DQNConfig
    exploration_weights: np.ndarray | None

    def act(self, obs: Mapping[str, np.ndarray], action_mask: np.ndarray | None = None,
            greedy: bool = True) -> int: ...

    def learn(self, env: Any, callback: Callable[[Progress], bool | None] | None = None,
              exploration_weights: np.ndarray | None = None) -> LearnResult: ...

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state_dict: Mapping[str, Any]) -> None: ...

    def save(self, path: str | os.PathLike) -> None: ...
