"""Action choice under an action mask: greedy, epsilon schedule, knowledge-guided random actions.

Knowledge-guided exploration (RAPid-Learn): when the diagnosis marks actions or entities as
new, the agent passes `exploration_weights` that up-weight them, so random actions try the new
things more often than the known ones. Without weights, random actions are uniform over the
allowed actions. A masked action is never chosen, greedy or random.
"""

from __future__ import annotations

import numpy as np

from kb_agent.learning.errors import LearnerConfigError


def linear_epsilon(step: int, initial: float, final: float, decay_steps: float) -> float:
    """Epsilon after `step` steps of a linear decay from `initial` to `final` over `decay_steps`."""
    if decay_steps <= 0 or step >= decay_steps:
        return final
    return initial + (final - initial) * (step / decay_steps)


def check_mask(mask: np.ndarray | None, n_actions: int) -> np.ndarray | None:
    """The mask as a bool array of length n_actions (None: every action allowed)."""
    if mask is None:
        return None
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != (n_actions,):
        raise LearnerConfigError(f"action_mask has shape {mask.shape}, the learner has {n_actions} actions")
    if not mask.any():
        raise LearnerConfigError("action_mask allows no action: the env must allow at least one")
    return mask


def check_weights(weights: np.ndarray | None, n_actions: int) -> np.ndarray | None:
    """Exploration weights as a float64 array of length n_actions, or None for uniform."""
    if weights is None:
        return None
    weights = np.asarray(weights, dtype=np.float64)
    if weights.shape != (n_actions,):
        raise LearnerConfigError(f"exploration_weights has shape {weights.shape}, the learner has {n_actions} actions")
    if not np.all(np.isfinite(weights)) or np.any(weights < 0) or not weights.any():
        raise LearnerConfigError("exploration_weights must be finite, >= 0 and not all zero")
    return weights


def random_action(rng: np.random.Generator, n_actions: int, mask: np.ndarray | None = None,
                  weights: np.ndarray | None = None) -> int:
    """A random allowed action, drawn proportionally to `weights` (uniform when None)."""
    if weights is None and mask is None:
        return int(rng.integers(n_actions))
    p = np.ones(n_actions) if weights is None else weights.copy()
    if mask is not None:
        p[~mask] = 0.0
        if not p.any():  # every weighted action is masked here: fall back to uniform over allowed
            p = mask.astype(np.float64)
    cumulative = np.cumsum(p)
    # searchsorted on the cumulative weights: cheaper per step than rng.choice(p=...)
    index = int(np.searchsorted(cumulative, rng.random() * cumulative[-1], side="right"))
    return min(index, n_actions - 1)


def greedy_action(q_values: np.ndarray, mask: np.ndarray | None = None) -> int:
    """The allowed action with the highest Q value."""
    if mask is None:
        return int(np.argmax(q_values))
    return int(np.argmax(np.where(mask, q_values, -np.inf)))
