"""Fixed-size vectors over placeholder slots: observations, goals and actions for the learners.

The layout is the KB's known entities and actions followed by its placeholder slots, so the
sizes never change when a novelty adds an entity or an action: the diagnosis fills a slot
instead, and a network trained before the novelty can be transferred after it.

Goals (HER's ``desired_goal``) are ``[targets | at_least | at_most]`` over the *goal
features* (each unary fluent and predicate of the KB on each entity slot, then the goal
slots for novel ground atoms such as ``S X``, a new state S of entity X): a feature with
``at_least`` set must be >= its target, with ``at_most`` <= it, with both equal, with
neither it is free. ``achieved_goal`` carries the feature values with the same masks, so
hindsight relabelling keeps the masks and swaps the targets.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from kb_agent.kb import INITIAL, Atom, FluentRef, KnowledgeBase, State

BEAMS = 8
TOLERANCE = 1e-6


def squash(x: np.ndarray | float) -> np.ndarray:
    """Counts to [0, 1): monotonic, so comparisons of squashed values equal those of counts."""
    x = np.maximum(np.asarray(x, dtype=np.float32), 0.0)
    return x / (x + 4.0)


@dataclass(frozen=True)
class Feature:
    """One goal feature: a ground fluent or a ground atom."""

    symbol: str
    entity: str | None  # None for a goal-slot atom given whole in ``atom``
    numeric: bool
    atom: Atom | None = None

    def key(self) -> Atom | FluentRef:
        """What to look up in a state: the ground fluent or the ground atom."""
        if self.atom is not None:
            return self.atom
        return FluentRef(self.symbol, (self.entity,)) if self.numeric else Atom(self.symbol, (self.entity,))


class Layout:
    """Entity, action and goal-feature slots of a KnowledgeBase (base first, then placeholders)."""

    def __init__(self, kb: KnowledgeBase):
        slots = kb.slots
        # the initial domain's entities and actions come first; whatever a novelty added is
        # seen only through a placeholder slot, so sizes never change
        self.entities: list[str | None] = [e for e, ent in kb.entities.items() if ent.provenance == INITIAL]
        self.entities += _slot_names(slots.of_kind("entity"), slots.capacity["entity"])
        self.actions: list[str | None] = [a for a, prov in kb.actions.items() if prov == INITIAL]
        self.actions += _slot_names(slots.of_kind("action"), slots.capacity["action"])
        self.features = self._features(kb)
        self._keys = [(None, False) if f is None else (f.key(), f.numeric) for f in self.features]
        self.entity_index = {e: i for i, e in enumerate(self.entities) if e is not None}
        self.action_index = {a: i for i, a in enumerate(self.actions) if a is not None}

    def _features(self, kb: KnowledgeBase) -> list[Feature | None]:
        goal_slots = slots_of(kb, "goal")
        # only the initial domain's symbols get per-entity features; novel ones take goal slots
        base_symbols = [(f.name, True) for f in kb.fluents.values() if f.arity == 1 and f.provenance == INITIAL]
        base_symbols += [(p.name, False) for p in kb.predicates.values() if p.arity == 1 and p.provenance == INITIAL]
        # empty entity slots keep their place, so feature positions never move
        features: list[Feature | None] = []
        for symbol, numeric in base_symbols:
            features += [Feature(symbol, e, numeric) if e is not None else None for e in self.entities]
        features += [Feature(a.predicate, None, False, a) if a is not None else None for a in goal_slots]
        return features

    # --- sizes -----------------------------------------------------------------------

    @property
    def obs_dim(self) -> int:
        n = len(self.entities)
        return BEAMS * n + n + (n + 1) + len(self.features)

    @property
    def goal_dim(self) -> int:
        return 3 * len(self.features)

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    # --- vectors ---------------------------------------------------------------------

    def feature_values(self, state: State) -> np.ndarray:
        values, atoms = state.values, state.atoms
        raw = [0.0 if key is None else (float(values.get(key) or 0) if numeric else float(key in atoms))
               for key, numeric in self._keys]
        return squash(np.array(raw, dtype=np.float32))

    def observation(self, obs: Mapping[str, Any], info: Mapping[str, Any], values: np.ndarray) -> np.ndarray:
        """Lidar x entity slots, inventory, selected item (one-hot) and the goal features
        (``values``, from :meth:`feature_values`)."""
        n = len(self.entities)
        lidar = np.zeros((BEAMS, n), dtype=np.float32)
        columns = [(j, self.entity_index.get(name)) for j, name in enumerate(info["entity_names"])]
        raw = np.asarray(obs["lidar"], dtype=np.float32)
        for j, i in columns:
            if i is not None:
                col = raw[:, j]
                lidar[:, i] = np.where(col > 0, 1.0 / np.maximum(col, 1.0), 0.0)
        inventory = np.zeros(n, dtype=np.float32)
        for name, count in info["inventory"].items():
            if name in self.entity_index:
                inventory[self.entity_index[name]] = count
        selected = np.zeros(n + 1, dtype=np.float32)
        held = info.get("selected")
        selected[self.entity_index[held] + 1 if held in self.entity_index else 0] = 1.0
        return np.concatenate([lidar.ravel(), squash(inventory), selected, values])

    def goal(self, start: State, expected: State) -> Goal:
        """The goal of reaching ``expected`` from ``start``: every goal feature the change
        touches, as at-least (it grew), at-most (it shrank) or equal (a fact turned over).

        What shrinks is what the change costs, not what it is for: where something grows or
        a fact turns over, counts that shrink are left free. As absolute bounds (at most
        what remains of an item held at the failure) they would make the goal unreachable
        from any state holding more, which exploration makes all the time (crafting more of
        the item on the way), and no hindsight goal would teach it."""
        before, after = self.feature_values(start), self.feature_values(expected)
        at_least = np.zeros_like(after)
        at_most = np.zeros_like(after)
        for i, feature in enumerate(self.features):
            if feature is None or before[i] == after[i]:
                continue
            if feature.numeric:
                (at_least if after[i] > before[i] else at_most)[i] = 1.0
            else:
                at_least[i] = at_most[i] = 1.0
        gains = at_least.astype(bool)
        if gains.any():
            costs = at_most.astype(bool) & ~gains
            at_most[costs] = 0.0
        return Goal(after, at_least, at_most)

    def action_mask(self, action_names: list[str]) -> np.ndarray:
        present = set(action_names)
        return np.array([a is not None and a in present for a in self.actions], dtype=bool)


def _slot_names(filled, capacity: int) -> list[str | None]:
    names: list[str | None] = [None] * capacity
    for slot in filled:
        names[slot.index] = slot.name
    return names


def slots_of(kb: KnowledgeBase, kind: str) -> list[Atom | None]:
    """Goal slots as ground atoms (their names are ``predicate entity ...``)."""
    names = _slot_names(kb.slots.of_kind(kind), kb.slots.capacity[kind])
    return [Atom(n.split()[0], tuple(n.split()[1:])) if n else None for n in names]


@dataclass(frozen=True)
class Goal:
    """Targets and masks over the goal features (see the module docstring)."""

    targets: np.ndarray
    at_least: np.ndarray
    at_most: np.ndarray

    def vector(self) -> np.ndarray:
        return np.concatenate([self.targets, self.at_least, self.at_most]).astype(np.float32)

    def achieved(self, values: np.ndarray, start: np.ndarray | None = None) -> np.ndarray:
        """The achieved goal: the feature values, with this goal's masks widened (when the
        episode's ``start`` values are given) to every feature changed since the start, so
        hindsight goals are the sub-goals the episode actually reached (an item collected on
        the way to the goal's own ...), not only new values of the goal's own features."""
        at_least, at_most = self.at_least, self.at_most
        if start is not None:
            at_least = np.maximum(at_least, (values > start).astype(np.float32))
            at_most = np.maximum(at_most, (values < start).astype(np.float32))
        return np.concatenate([values, at_least, at_most]).astype(np.float32)

    def reached(self, state_values: np.ndarray) -> bool:
        return bool(compute_reward(self.achieved(state_values), self.vector()) == 0.0)


def compute_reward(achieved: np.ndarray, desired: np.ndarray, info: Any = None) -> np.ndarray:
    """The relaxed HER reward: 0 where the desired goal holds in the achieved one, else -1.
    Pure and vectorized: works on one goal or on a batch (..., 3 * n_features)."""
    achieved, desired = np.asarray(achieved), np.asarray(desired)
    g = desired.shape[-1] // 3
    values, targets = achieved[..., :g], desired[..., :g]
    at_least, at_most = desired[..., g:2 * g] > 0.5, desired[..., 2 * g:] > 0.5
    ok = (~at_least | (values >= targets - TOLERANCE)) & (~at_most | (values <= targets + TOLERANCE))
    return np.where(ok.all(axis=-1), 0.0, -1.0).astype(np.float32)
