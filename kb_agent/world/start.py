"""What `reset(options=...)` may ask for, checked against the world's names.

Options: `inventory` {item: count} and `facing` (the entity type placed in front of the
agent), both defaulting to the world file's `start`; `selected` item; `world` {entity type:
count} overriding the default counts; `states` {entity type: [state, ...]} given to every
entity of that type. Counts of free space, the border and `near` entities are derived from
the map and ignored. A new seeded map honours the rest as far as it allows (entities beyond
the free cells are dropped; the faced entity is placed even where its count is 0;
`selected` holds only if the inventory has the item).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from kb_agent.errors import KBAgentError
from kb_agent.world.compiled import CompiledWorld

OPTION_KEYS = ("inventory", "selected", "facing", "world", "states")


@dataclass(frozen=True)
class StartRequest:
    """Reset options resolved to ids."""

    counts: tuple[int, ...]
    facing: int | None
    inventory: tuple[int, ...]
    selected: int | None
    states: tuple[tuple[int, tuple[str, ...]], ...]


def parse_options(world: CompiledWorld, options: dict[str, Any] | None) -> StartRequest:
    """Reset options as a StartRequest; KBAgentError naming any unknown key or name."""
    options = dict(options or {})
    unknown = [key for key in options if key not in OPTION_KEYS]
    if unknown:
        raise KBAgentError(f"unknown reset option(s) {unknown}; expected some of {list(OPTION_KEYS)}")
    entity_ids = {name: i for i, name in enumerate(world.entity_names)}
    item_ids = {name: i for i, name in enumerate(world.item_names)}
    counts = list(world.counts)
    for name, count in (options.get("world") or {}).items():
        kind = _lookup(entity_ids, name, "entity type")
        if kind not in (world.free, world.border) and not _is_near(world, kind):
            counts[kind] = max(int(count), 0)
    inventory = [0] * len(world.item_names)
    start_inventory = options.get("inventory", world.spec.start.inventory) or {}
    for name, count in start_inventory.items():
        inventory[_lookup(item_ids, name, "item")] = max(int(count), 0)
    selected = options.get("selected")
    selected_id = None if selected in (None, "", world.spec.map.free) else _lookup(item_ids, selected, "item")
    if selected_id is not None and inventory[selected_id] == 0:
        selected_id = None
    facing = options.get("facing", world.spec.start.facing)
    facing_id = None if facing is None else _lookup(entity_ids, facing, "entity type")
    states = tuple((_lookup(entity_ids, name, "entity type"), tuple(sorted(set(values))))
                   for name, values in (options.get("states") or {}).items())
    known_states = world.spec.states
    for _, values in states:
        for state in values:
            if state not in known_states:
                raise KBAgentError(f"unknown entity state {state!r} in reset options; "
                                   f"expected one of {known_states}")
    return StartRequest(tuple(counts), facing_id, tuple(inventory), selected_id, states)


def _lookup(ids: dict[str, int], name: str, kind: str) -> int:
    if name not in ids:
        raise KBAgentError(f"unknown {kind} {name!r} in reset options; expected one of {list(ids)}")
    return ids[name]


def _is_near(world: CompiledWorld, kind: int) -> bool:
    return any(kind == near for near, _ in world.near)
