"""The MDP formed on the fly at a failure: start at the failure state, reach the goal.

Episodes reset the world to new seeded maps with a failure state's inventory, selected
item, faced entity, entity counts and entity states (as far as the world allows); when an
executor failed from several states, each episode draws one of them (with its own goal). A
start may instead be reached as the task reaches it: a new map, then the steps of the KB's
plan up to the failed one, each carried out by its executor (``StartState.prefix``, run by the
``reach`` the MDP is given), so the executor also meets the places the task's own plans lead
to, not only maps drawn round a faced entity; and a start may come with a first try, the
env actions its executor takes before the policy (``StartState.first``): the episode then
begins where the try leaves the world, on a map where it falls short, as the policy is used. The goal
is the failed operator's expected effects; the reward is the relaxed HER reward (0 when the
goal holds, -1 otherwise). An action that did nothing is masked until the observation changes, so
an episode never spends itself repeating a no-op. Observations, goals and actions use the KB's placeholder
layout, so their sizes are fixed across novelties.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import gymnasium as gym
import numpy as np

from kb_agent.agent.archive import Archive, Entry
from kb_agent.agent.config import DEFAULTS
from kb_agent.agent.detector import Detector
from kb_agent.agent.encoding import Goal, Layout, compute_reward
from kb_agent.agent.executors import DeadEnds, held_back
from kb_agent.agent.places import local
from kb_agent.kb import State




@dataclass(frozen=True)
class StartState:
    """What a reset reproduces: the world as the detector saw it when the operator failed."""

    inventory: dict[str, int]
    selected: str | None
    facing: str | None
    world: dict[str, int]
    states: dict[str, list[str]] = field(default_factory=dict)
    # reached on a new map by these steps (operator, args) of the KB's plan, each carried out
    # by its executor, where that leads to this state; else set up by the reset options
    prefix: tuple[tuple[str, tuple[str, ...]], ...] = ()
    # env actions an executor tries before its policy (``LearnedExecutor.first``): an episode
    # begins where they leave the world, on a map where they fall short of the goal
    first: tuple[str, ...] = ()

    @classmethod
    def from_info(cls, info: dict[str, Any]) -> StartState:
        return cls(dict(info["inventory"]), info.get("selected"), info.get("facing"),
                   dict(info["world"]), {k: list(v) for k, v in (info.get("states") or {}).items()})

    def key(self) -> tuple:
        """A hashable summary, for counting visits."""
        return (tuple(sorted((k, v) for k, v in self.inventory.items() if v)), self.selected, self.facing,
                tuple(sorted(self.world.items())), tuple(sorted((k, tuple(v)) for k, v in self.states.items())),
                self.prefix, self.first)

    def options(self) -> dict[str, Any]:
        options: dict[str, Any] = {"inventory": self.inventory, "world": self.world, "states": self.states}
        if self.selected:
            options["selected"] = self.selected
        if self.facing:
            options["facing"] = self.facing
        return options


def task_key(task: tuple[StartState | None, Goal]) -> tuple:
    """What tells two (start, goal) tasks apart."""
    start, goal = task
    return (start.key() if start else None, goal.vector().tobytes())


def merge_tasks(*lists) -> list:
    """The tasks of every list, each once, in order."""
    return list({task_key(task): task for tasks in lists for task in tasks}.values())


class ExecutorMDP(gym.Env):
    """A goal-conditioned env over a world env, in the KB's slot layout."""

    metadata = {"render_modes": []}

    def __init__(self, world: gym.Env, layout: Layout, detector: Detector,
                 tasks: list[tuple[StartState | None, Goal]], max_steps: int = 50, seed: int = 0,
                 hindsight_subgoals: bool = True, return_share: float = 0.0, log=None, places=None,
                 new: set[str] = frozenset(),
                 hold: Callable[[State], set[str]] | None = None,
                 reach: Callable[[gym.Env, tuple, int], tuple | None] | None = None):
        if not tasks:
            raise ValueError("an ExecutorMDP needs at least one (start, goal) task")
        self.world, self.layout, self.detector = world, layout, detector
        self.tasks, self.max_steps = list(tasks), max_steps
        self.goal = self.tasks[0][1]
        self.hindsight_subgoals = hindsight_subgoals
        # Go-Explore's "return, then explore" with a reverse curriculum: a share of episodes
        # start from a state reached before (kb_agent.agent.archive), its cells made of the
        # facts about ``new`` things (the novelty's entities and states)
        self.return_share = return_share
        self.first_maps = DEFAULTS.first_maps  # maps drawn for a start's first try to fall short (_reset_world)
        self._outcomes: deque[bool] = deque(maxlen=DEFAULTS.recent_episodes)  # the last real episodes: solved or not
        self.log = log  # a TransitionLog: every step is evidence for action models too
        self.places = places  # and where each step that worked was taken (kb_agent.agent.places)
        self._seen: tuple | None = None  # the last (obs, info) of the world
        self.hold = hold  # env actions held back in a state, as where the executor runs (executors.Reserve)
        self._held: dict[State, set[str]] = {}  # the KB does not change while an MDP trains
        self.reach = reach  # (world, prefix, seed) -> (obs, info) where the prefix's steps ran, or None
        self._state = None
        self._input: dict | None = None  # the last observation, where a no-op is masked
        self.archive = Archive(set(new), detector.names.facing, detector.names.inventory)
        self._from: Entry | None = None  # the archive entry this episode started from
        self._start_values: np.ndarray | None = None
        self._rng = np.random.default_rng(seed)
        box = lambda n: gym.spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)  # noqa: E731
        self.observation_space = gym.spaces.Dict({"observation": box(layout.obs_dim),
                                                  "achieved_goal": box(layout.goal_dim),
                                                  "desired_goal": box(layout.goal_dim)})
        self.action_space = gym.spaces.Discrete(layout.n_actions)
        self._steps = 0
        self._world_actions: dict[str, int] = {}
        self._dead_ends = DeadEnds()

    def compute_reward(self, achieved_goal, desired_goal, info=None) -> np.ndarray:
        return compute_reward(achieved_goal, desired_goal, info)

    def _encode(self, obs, info) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        state = self.detector.state(info)
        values = self.layout.feature_values(state)
        if self._start_values is None:
            self._start_values = values
        achieved = self.goal.achieved(values, self._start_values if self.hindsight_subgoals else None)
        desired = self.goal.vector()
        success = bool(compute_reward(achieved, desired) == 0.0)
        encoded = {"observation": self.layout.observation(obs, info, values), "achieved_goal": achieved,
                   "desired_goal": desired}
        mask = self._dead_ends.mask(encoded, self.layout.action_mask(info["action_names"]))
        if self.hold is not None:
            if state not in self._held:
                self._held[state] = self.hold(state)
            mask = held_back(mask, self.layout, self._held[state])
        return encoded, {"is_success": success, "action_mask": mask, "world": info, "state": state}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._steps = 0
        self._start_values = None
        self._dead_ends = DeadEnds()
        world_seed = int(self._rng.integers(2**31 - 1))
        start, self.goal = self._draw_start()
        obs, info = self._reset_world(start, world_seed)
        self._world_actions = {name: i for i, name in enumerate(info["action_names"])}
        encoded, out = self._encode(obs, info)
        self._state, self._input, self._seen = out["state"], encoded, (obs, info)
        return encoded, out

    def _reset_world(self, start: StartState | None, seed: int):
        """The world at ``start`` on a new map (:meth:`_set_up`), and where the start has a first
        try, where that try leaves it: the policy is used only where the try falls short (a
        policy trained where the try already works never meets the maps it is used on), so
        maps where it reaches the goal are drawn again, up to ``first_maps``, then the start
        as set up, without the try. A try that seldom falls short so gets about twice its
        share of episodes, not all of them (why ``first_maps`` is small:
        docs/decisions/evidence.md). Each step of a try is an env step, counted."""
        for _ in range(self.first_maps if start is not None and start.first else 0):
            tried = self._first_try(start.first, *self._set_up(start, seed))
            if tried is not None:
                return tried
            seed = int(self._rng.integers(2**31 - 1))
        return self._set_up(start, seed)

    def _first_try(self, actions: tuple[str, ...], obs, info):
        """(obs, info) where ``actions``, taken in turn as ``LearnedExecutor._known_first``
        takes them (up to one the world does not have), leave the world, or None where they
        reach the goal or end the episode."""
        names = list(info["action_names"])
        for action in actions:
            if action not in names:
                break
            obs, _, done, cut, info = self.world.step(names.index(action))
            if done or cut:
                return None
        reached = self.goal.reached(self.layout.feature_values(self.detector.state(info)))
        return None if reached else (obs, info)

    def _set_up(self, start: StartState | None, seed: int):
        """The world at ``start`` on a new map: through its prefix where it has one and that
        leads there (every step of it an env step, counted as any other), else by the
        reset options."""
        if start is not None and start.prefix and self.reach is not None:
            reached = self.reach(self.world, start.prefix, seed)
            if reached is not None and replace(StartState.from_info(reached[1]), prefix=start.prefix,
                                               first=start.first) == start:
                return reached
        return self.world.reset(seed=seed, options=start.options() if start else None)

    def _draw_start(self) -> tuple[StartState | None, Goal]:
        self._from = None
        if self.archive.entries and self._rng.random() < self.practice_share():
            self._from = self.archive.draw(self._rng)
            return self._from.start, self._from.goal
        return self.tasks[int(self._rng.integers(len(self.tasks)))]

    def practice_share(self) -> float:
        """The share of episodes that return to a reached state: ``return_share`` scaled by
        how often the task as posed failed of late. Go-Explore explores, then robustifies:
        once real episodes succeed, practice only halves the episodes that count (the
        measurement: docs/decisions/evidence.md)."""
        if not self._outcomes:
            return self.return_share
        return self.return_share * (1.0 - sum(self._outcomes) / len(self._outcomes))

    def _remember(self, info: dict[str, Any], state) -> None:
        start = StartState.from_info(info)
        self.archive.remember(start.key(), start, self.goal, state)

    def _episode_end(self, success: bool) -> None:
        if self._from is None:
            self._outcomes.append(success)
        else:
            self._from.tries += 1
            self._from.successes += int(success)
            self._from = None

    def step(self, action: int):
        name = self.layout.actions[int(action)]
        if name is None or name not in self._world_actions:
            raise ValueError(f"action slot {action} ({name!r}) is not available in this world (masked)")
        cells = local(*self._seen) if self.places is not None and self._seen is not None else None
        obs, _, world_done, world_cut, info = self.world.step(self._world_actions[name])
        self._steps += 1
        self._seen = (obs, info)
        if cells is not None and info["action_effect"]:
            self.places.add(name, self.log.era if self.log is not None else 0, cells)
        if not info["action_effect"]:  # masked while the input stays the same: no loop on a no-op
            self._dead_ends.add(self._input, int(action))
        encoded, out = self._encode(obs, info)
        self._input = encoded
        if self.return_share and info["action_effect"]:
            self._remember(info, out["state"])
        if self.log is not None:
            self.log.add(name, self._state, out["state"])
        self._state = out["state"]
        reward = float(compute_reward(encoded["achieved_goal"], encoded["desired_goal"]))
        terminated = out["is_success"]
        truncated = not terminated and (self._steps >= self.max_steps or world_done or world_cut)
        out["counts_for_success"] = self._from is None  # practice from the archive does not count
        if terminated or truncated:
            self._episode_end(terminated)
        return encoded, reward, terminated, truncated, out

