"""Learners of executors: double DQN and HER, with transfer and knowledge-guided exploration.

The only package that imports torch, and it does so lazily: `from kb_agent.learning import
HERConfig` is cheap; `DQN` and `HER` load torch when first touched.

Transfer, as RAPid-Learn+HER+TL does it::

    learner = HER(HERConfig(total_steps=20_000), obs_dim=8, goal_dim=8, n_actions=8)
    result = learner.learn(env)            # until 0.99 success over 100 episodes, or the budget
    successor = HER(HERConfig(), obs_dim=8, goal_dim=8, n_actions=8)
    successor.load_state_dict(learner.state_dict())   # starts where the last executor ended
"""

from __future__ import annotations

import importlib

# public name -> module that defines it (imported on first use, like the CLI's registry)
_EXPORTS = {
    "DQNConfig": "kb_agent.learning.config",
    "HERConfig": "kb_agent.learning.config",
    "Progress": "kb_agent.learning.progress",
    "LearnResult": "kb_agent.learning.progress",
    "CheckpointError": "kb_agent.learning.errors",
    "TransferError": "kb_agent.learning.errors",
    "LearnerConfigError": "kb_agent.learning.errors",
    "DQN": "kb_agent.learning.dqn",
    "HER": "kb_agent.learning.her",
    "BitFlipEnv": "kb_agent.learning.bitflip",
    "load_learner": "kb_agent.learning.learners",
    "Learner": "kb_agent.learning.protocol",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'kb_agent.learning' has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)
