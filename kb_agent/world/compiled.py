"""A validated world turned into what the env runs on: ids, action table, compiled rules.

Ids follow the world file's order (entities, then items, then actions as declared, each
novelty's additions after those before it), so they are the same in every process.
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.world.rules import CompiledRule, compile_rule
from kb_agent.world.spec import NAVIGATION_ACTIONS, WorldSpec

# action kinds of the action table
FORWARD, LEFT, RIGHT, RULE, APPROACH, SELECT = range(6)


@dataclass(frozen=True)
class CompiledWorld:
    """Everything about a world that does not change during an episode."""

    spec: WorldSpec
    entity_names: tuple[str, ...]
    item_names: tuple[str, ...]
    action_names: tuple[str, ...]
    actions: tuple[tuple[int, int], ...]          # per action index: (kind, argument id)
    rules: tuple[tuple[CompiledRule, ...], ...]   # per world action id: its rules in order
    counts: tuple[int, ...]                       # default count per entity type id
    near: tuple[tuple[int, int], ...]             # (entity id, entity id it is placed beside)
    movers: tuple[int, ...]                       # entity type ids that walk at random
    rooms: int                                    # rooms side by side (1: one open room)
    doorway: int                                  # entity type id in each doorway (-1: free space)
    goal: tuple[tuple[int, int], ...]             # (item id, minimum count)
    free: int
    border: int

    @classmethod
    def from_spec(cls, spec: WorldSpec) -> "CompiledWorld":
        entity_names, item_names = tuple(spec.entities), tuple(spec.items)
        entity_ids = {name: i for i, name in enumerate(entity_names)}
        item_ids = {name: i for i, name in enumerate(item_names)}
        names, table = action_table(spec)
        per_action: list[list[CompiledRule]] = [[] for _ in spec.actions]
        for rule in spec.rules:
            per_action[spec.actions.index(rule.action)].append(compile_rule(rule, entity_ids, item_ids))
        return cls(
            spec=spec, entity_names=entity_names, item_names=item_names,
            action_names=names, actions=table, rules=tuple(tuple(r) for r in per_action),
            counts=tuple(e.count for e in spec.entities.values()),
            near=tuple((entity_ids[n], entity_ids[e.near]) for n, e in spec.entities.items() if e.near),
            movers=tuple(entity_ids[n] for n, e in spec.entities.items() if e.moves == "random_walk"),
            rooms=spec.map.rooms.count if spec.map.rooms else 1,
            doorway=entity_ids[spec.map.rooms.door] if spec.map.rooms and spec.map.rooms.door else -1,
            goal=tuple((item_ids[i], n) for i, n in spec.goal.inventory.items()),
            free=entity_ids[spec.map.free], border=entity_ids[spec.map.border],
        )


def action_table(spec: WorldSpec) -> tuple[tuple[str, ...], tuple[tuple[int, int], ...]]:
    """Action names in index order and their (kind, argument) entries.

    Order: navigation, the world's actions, `approach <entity>` for every approachable
    entity type (never free space or the border), `select <item>` for every item.
    """
    names: list[str] = list(NAVIGATION_ACTIONS)
    table: list[tuple[int, int]] = [(FORWARD, 0), (LEFT, 0), (RIGHT, 0)]
    for i, action in enumerate(spec.actions):
        names.append(action)
        table.append((RULE, i))
    structural = (spec.map.free, spec.map.border)
    for i, (name, entity) in enumerate(spec.entities.items()):
        if entity.approachable and name not in structural:
            names.append(f"approach {name}")
            table.append((APPROACH, i))
    for i, item in enumerate(spec.items):
        names.append(f"select {item}")
        table.append((SELECT, i))
    return tuple(names), tuple(table)
