"""The gymnasium environment: a gridworld whose rules come from a world file.

See :mod:`kb_agent.world` for the observation layout and every `info` key.
"""

from __future__ import annotations

import hashlib

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from kb_agent.errors import KBAgentError
from kb_agent.world.compiled import APPROACH, FORWARD, RIGHT, RULE, SELECT, CompiledWorld
from kb_agent.world.grid import Geometry
from kb_agent.world.lidar import N_BEAMS, Lidar
from kb_agent.world.mapgen import generate_map
from kb_agent.world.rules import NO_ID, WorldState
from kb_agent.world.spec import WorldSpec
from kb_agent.world.start import parse_options


class InvalidActionError(KBAgentError, ValueError):
    """An action index outside the action space."""


class GridWorldEnv(gym.Env):
    """A data-driven Minecraft-like gridworld (the successor of NovelGridworlds)."""

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}

    def __init__(self, world: WorldSpec, render_mode: str | None = None,
                 max_steps: int | None = None, seed: int | None = None):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise KBAgentError(f"unknown render_mode {render_mode!r}; "
                               f"expected one of {self.metadata['render_modes']}")
        self.world = CompiledWorld.from_spec(world)
        self.render_mode = render_mode
        self.max_steps = max_steps or world.max_steps
        self.geometry = Geometry(world.map.width, world.map.height)
        self.lidar = Lidar(world.map.width, world.map.height, len(self.world.entity_names))
        n_items = len(self.world.item_names)
        self.action_space = spaces.Discrete(len(self.world.action_names))
        self.observation_space = spaces.Dict({
            "lidar": spaces.Box(0.0, float(self.lidar.max_range),
                                (N_BEAMS, len(self.world.entity_names)), np.float32),
            "inventory": spaces.Box(0.0, np.inf, (n_items,), np.float32),
            "selected": spaces.Discrete(n_items + 1),
        })
        self._default_seed = seed
        self._state: WorldState | None = None
        self._steps = 0
        self._states_view: dict[str, list[str]] = {}

    # -- gymnasium API -------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is None and self._state is None:
            seed = self._default_seed
        super().reset(seed=seed)
        # chance rules draw from a stream of their own, derived from the episode's without
        # advancing it: maps stay as they were, and do not depend on how many draws were made
        state = repr(self.np_random.bit_generator.state).encode()
        self._chance = np.random.default_rng(int.from_bytes(hashlib.sha256(state).digest()[:8], "little"))
        request = parse_options(self.world, options)
        grid, agent, heading = generate_map(self.world, self.geometry, self.np_random, list(request.counts),
                                            request.facing, strict="world" not in (options or {}))
        counts = [0] * len(self.world.entity_names)
        for kind in grid:
            counts[kind] += 1
        selected = NO_ID if request.selected is None else request.selected
        self._state = WorldState(grid, agent, heading, list(request.inventory), selected, counts, {})
        for kind, names in request.states:
            for cell, other in enumerate(grid):
                if other == kind and names:
                    self._state.cell_states[cell] = names
        self.lidar.invalidate()
        self._steps = 0
        self._refresh_states_view()
        return self._observe(), self._info(True, "", self._goal_holds(self._state))

    def step(self, action):
        state = self._require_state()
        if not isinstance(action, (int, np.integer)) or not 0 <= action < self.action_space.n:
            raise InvalidActionError(f"invalid action {action!r}; expected an integer in "
                                     f"[0, {self.action_space.n}) (see info['action_names'])")
        kind, arg = self.world.actions[action]
        if kind == RULE:
            effect, reason = self._act_rule(state, arg)
        elif kind == FORWARD:
            effect, reason = self._forward(state)
        elif kind == APPROACH:
            effect, reason = self._approach(state, arg)
        elif kind == SELECT:
            effect, reason = self._select(state, arg)
        else:  # a turn: right is clockwise, left three quarters clockwise
            state.heading = (state.heading + (1 if kind == RIGHT else 3)) % 4
            effect, reason = True, ""
        if self.world.movers:
            self._move(state)
        self._steps += 1
        success = self._goal_holds(state)
        truncated = self._steps >= self.max_steps and not success
        info = self._info(effect, reason, success)
        return self._observe(), 1.0 if success else 0.0, success, truncated, info

    def render(self):
        from kb_agent.world import render
        if self.render_mode == "ansi":
            return render.render_ansi(self)
        if self.render_mode == "rgb_array":
            return render.render_rgb(self)
        return None

    # -- actions -------------------------------------------------------------------------

    def _move(self, state: WorldState) -> None:
        """Every entity of a moving type steps to a free neighbouring cell (not the agent's)
        or stays, each choice as likely, in cell order, with the states it carries. Draws come
        from the chance stream: maps stay as they were."""
        movers, free, grid = set(self.world.movers), self.world.free, state.grid
        moved = carried = False
        for cell in [c for c, kind in enumerate(grid) if kind in movers]:
            choices = [cell] + [other for _, other in self.geometry.neighbours[cell]
                                if grid[other] == free and other != state.agent]
            target = choices[int(self._chance.integers(len(choices)))]
            if target == cell:
                continue
            grid[target], grid[cell] = grid[cell], free
            if cell in state.cell_states:
                state.cell_states[target] = state.cell_states.pop(cell)
                carried = True
            moved = True
        if moved:
            self.lidar.invalidate()
        if carried:
            self._refresh_states_view()

    def _forward(self, state: WorldState) -> tuple[bool, str]:
        front = state.agent + self.geometry.offsets[state.heading]
        if state.grid[front] != self.world.free:
            return False, "blocked"
        state.agent = front
        return True, ""

    def _act_rule(self, state: WorldState, action: int) -> tuple[bool, str]:
        front = state.agent + self.geometry.offsets[state.heading]
        rules = self.world.rules[action]
        for rule in rules:
            if rule.applies(state, front, self.geometry.width, self.world.free) and (
                    rule.chance >= 1.0 or self._chance.random() < rule.chance):
                if rule.faced != NO_ID:
                    self.lidar.invalidate()
                if rule.fire(state, front):
                    self._refresh_states_view()
                return True, ""
        faced = state.grid[front]
        if rules and all(rule.facing not in (NO_ID, faced) for rule in rules):
            return False, f"nothing to {self.world.spec.actions[action]}"
        return False, "no rule applies"

    def _approach(self, state: WorldState, target: int) -> tuple[bool, str]:
        if state.counts[target] == 0:
            return False, "none on the map"
        if state.grid[state.agent + self.geometry.offsets[state.heading]] == target:
            return False, "already facing"
        found = self.geometry.nearest_beside(state.grid, state.agent, target, self.world.free)
        if found is None:
            return False, "no path"
        state.agent, state.heading = found
        return True, ""

    def _select(self, state: WorldState, item: int) -> tuple[bool, str]:
        if state.inventory[item] < 1:
            return False, "not in inventory"
        if state.selected == item:
            return False, "already selected"
        state.selected = item
        return True, ""

    # -- views ---------------------------------------------------------------------------

    def _require_state(self) -> WorldState:
        if self._state is None:
            raise KBAgentError("call reset() before step()")
        return self._state

    def _goal_holds(self, state: WorldState) -> bool:
        inventory = state.inventory
        return all(inventory[item] >= count for item, count in self.world.goal)

    def _observe(self) -> dict[str, Any]:
        state = self._state
        return {
            "lidar": self.lidar.scan(state.grid, state.agent, state.heading),
            "inventory": np.array(state.inventory, dtype=np.float32),
            "selected": state.selected + 1,
        }

    def _info(self, effect: bool, reason: str, success: bool) -> dict[str, Any]:
        state, world = self._state, self.world
        counts = dict(zip(world.entity_names, state.counts))
        counts[world.entity_names[world.free]] -= 1  # the agent's cell is not free
        front = state.agent + self.geometry.offsets[state.heading]
        return {
            "inventory": dict(zip(world.item_names, state.inventory)),
            "selected": None if state.selected == NO_ID else world.item_names[state.selected],
            "facing": world.entity_names[state.grid[front]],
            "world": counts,
            "states": {kind: list(names) for kind, names in self._states_view.items()},
            "entity_names": list(world.entity_names),
            "item_names": list(world.item_names),
            "action_names": list(world.action_names),
            "action_effect": effect,
            "reason": reason,
            "is_success": success,
        }

    def _refresh_states_view(self) -> None:
        """Visible states per entity type, rebuilt only when some entity's states change."""
        view: dict[int, set[str]] = {}
        for cell, names in self._state.cell_states.items():
            view.setdefault(self._state.grid[cell], set()).update(names)
        self._states_view = {self.world.entity_names[kind]: sorted(view[kind]) for kind in sorted(view)}

    # -- read-only views for rendering and tests -------------------------------------------

    @property
    def state(self) -> WorldState:
        """The live episode state (rendering and tests only; the agent uses obs and info)."""
        return self._require_state()

    @property
    def steps(self) -> int:
        return self._steps
