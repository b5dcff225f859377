"""The world: a fast, data-driven gymnasium gridworld with novelties as data files.

It knows nothing of the agent: rules come from `domains/<d>/world.yaml`, patched by
`novelties/<name>.yaml` files, and a small engine interprets them.

    >>> from kb_agent.world import make_env
    >>> env = make_env("domains/pogostick", novelties=[], seed=0)  # novelty names or files, stacked
    >>> obs, info = env.reset()
    >>> obs, reward, terminated, truncated, info = env.step(info["action_names"].index("forward"))

Actions (``Discrete(len(info["action_names"]))``, names stable strings), in index order:
``forward``, ``left``, ``right``; the world's own actions in file order (its ``actions:``;
novelties append theirs); ``approach <entity>`` for every entity type
except free space and the border (one step: shortest path to a free cell beside the
nearest reachable one, ending facing it); ``select <item>`` for every item type.

Observation, a ``gymnasium.spaces.Dict`` (fresh arrays every step, never live state):

- ``lidar``: float32 ``(8, len(entity_names))``; row k is the beam k * 45 degrees clockwise
  from the heading (0 ahead, 2 right, 4 behind, 6 left), column j the step count to the
  nearest entity of type ``entity_names[j]`` on that beam (1 = adjacent), 0 when none.
- ``inventory``: float32 ``(len(item_names),)``, counts in ``item_names`` order.
- ``selected``: int in ``Discrete(len(item_names) + 1)``; 0 none, i + 1 ``item_names[i]``.

``info`` (the only symbolic view the agent gets; reset's info has the same keys):

- ``inventory`` dict[str, int]: every item type, zeros included.
- ``selected`` str | None: the selected item (cleared when its count drops to 0).
- ``facing`` str: the entity type in front of the agent (free space, the border, or any
  other entity type).
- ``world`` dict[str, int]: cells of every entity type on the map; free space counts the
  free cells not occupied by the agent.
- ``states`` dict[str, list[str]]: the states visible per entity type, e.g.
  ``{"X": ["S"]}`` (entity type X in state S); types without states are absent.
- ``entity_names`` list[str]: entity types, the ``lidar`` column order.
- ``item_names`` list[str]: item types, the ``inventory`` order.
- ``action_names`` list[str]: the action index order.
- ``action_effect`` bool: whether the last action changed anything (True after reset).
- ``reason`` str: why it did not ("" otherwise): "blocked", "nothing to <action>",
  "no rule applies", "none on the map", "already facing", "no path", "not in inventory",
  "already selected". Never names a missing requirement.
- ``is_success`` bool: the task goal (world.yaml ``goal``) holds.

Reward is 1.0 on the step the goal holds, else 0.0; ``terminated`` when the goal holds,
``truncated`` when the step limit (world.yaml ``max_steps``, or ``max_steps=``) is reached.
Reset options: see :mod:`kb_agent.world.start`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from kb_agent.resources import domain_dir
from kb_agent.world.env import GridWorldEnv, InvalidActionError
from kb_agent.world.novelty import Novelty, apply_novelty, load_novelty
from kb_agent.world.render import save_episode
from kb_agent.world.spec import WorldSpec, load_world


__all__ = ["GridWorldEnv", "InvalidActionError", "Novelty", "WorldSpec", "apply_novelty",
           "build_world", "load_novelty", "load_world", "make_env", "save_episode"]


def build_world(domain: str | Path, novelties: Sequence[str | Path | Novelty] = ()) -> WorldSpec:
    """A domain's world (a folder, or a shipped domain's name) with the novelties applied in
    order (each on top of those before); a novelty's name is looked up in the domain folder's
    own ``novelties/`` first."""
    folder = domain_dir(domain)
    world = load_world(folder)
    for novelty in novelties:
        world = apply_novelty(world, novelty if isinstance(novelty, Novelty) else load_novelty(novelty, folder))
    return world


def make_env(domain: str | Path = "pogostick",
             novelties: Sequence[str | Path | Novelty] = (), render_mode: str | None = None,
             max_steps: int | None = None, seed: int | None = None) -> GridWorldEnv:
    """The gymnasium env of a domain (a folder or a shipped name) with novelties (names or files)."""
    return GridWorldEnv(build_world(domain, novelties), render_mode=render_mode,
                        max_steps=max_steps, seed=seed)


def _register() -> None:
    import gymnasium
    if "kb_agent/GridWorld-v0" not in gymnasium.registry:
        gymnasium.register(id="kb_agent/GridWorld-v0", entry_point="kb_agent.world:make_env")


_register()
