"""The learner classes by name, and loading a checkpoint of any of them."""

from __future__ import annotations

import os

from kb_agent.learning import checkpoint
from kb_agent.learning.dqn import DQN
from kb_agent.learning.errors import CheckpointError
from kb_agent.learning.her import HER

LEARNERS = {cls.__name__: cls for cls in (DQN, HER)}


def load_learner(path: str | os.PathLike, device: str | None = None) -> DQN:
    """The learner saved at `path`, of whichever class saved it (DQN or HER)."""
    name = checkpoint.read(path)["class"]
    if name not in LEARNERS:
        raise CheckpointError(path, f"holds a {name} learner; known learners: {', '.join(LEARNERS)}")
    return LEARNERS[name].load(path, device=device)
