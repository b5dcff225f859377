"""The rule engine: world rules compiled to index tuples, and the state they read and change.

Rules come from the world file (:class:`~kb_agent.world.spec.RuleSpec`); nothing here knows
any particular entity, item or action. An action's rules are tried in order and the first
whose condition holds fires (a rule with a ``chance`` below 1 fires only when the env's draw
says so; on a miss the next rule is tried). A negative inventory change is also a requirement, so no rule
can leave a count negative.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kb_agent.world.spec import RuleSpec

NO_ID = -1


@dataclass
class WorldState:
    """The mutable state of one episode: map, agent, inventory, entity states."""

    grid: list[int]                       # entity type id per cell, row-major
    agent: int                            # cell the agent stands on (free space underneath)
    heading: int                          # 0 north, 1 east, 2 south, 3 west
    inventory: list[int]                  # count per item id
    selected: int = NO_ID                 # item id, or NO_ID
    counts: list[int] = field(default_factory=list)   # cells per entity type id
    cell_states: dict[int, tuple[str, ...]] = field(default_factory=dict)  # cell -> sorted states


@dataclass(frozen=True, slots=True)
class CompiledRule:
    """A rule with names resolved to ids; `applies` and `fire` are the whole engine."""

    name: str
    action: str
    facing: int
    selected: int
    at_least: tuple[tuple[int, int], ...]
    less_than: tuple[tuple[int, int], ...]
    faced_has: tuple[str, ...]
    faced_lacks: tuple[str, ...]
    deltas: tuple[tuple[int, int], ...]
    faced: int
    add_faced: tuple[str, ...]
    remove_faced: tuple[str, ...]
    add_states: tuple[tuple[int, tuple[str, ...]], ...]
    remove_states: tuple[tuple[int, tuple[str, ...]], ...]
    chance: float = 1.0  # probability it fires where it applies (the env draws)
    clear_within: int = 0  # free space all around the faced cell up to this distance (0: no test)
    within: int = 0  # the `facing` type within this Manhattan distance of the agent, not faced (0: faced)
    beyond: int = 0  # with `within`: none of the `facing` type this close or closer (0: no test)

    def applies(self, state: WorldState, front: int, width: int = 0, free: int = 0) -> bool:
        """Whether this rule's condition holds with the agent facing cell `front` (``width``
        and ``free``: the map's, for a ``clear_within`` test)."""
        if self.within:
            if not _near(state, self.facing, self.within, width):
                return False
            if self.beyond and _near(state, self.facing, self.beyond, width):
                return False
        elif self.facing != NO_ID and state.grid[front] != self.facing:
            return False
        if self.selected != NO_ID and state.selected != self.selected:
            return False
        inventory = state.inventory
        for item, count in self.at_least:
            if inventory[item] < count:
                return False
        for item, count in self.less_than:
            if inventory[item] >= count:
                return False
        if self.faced_has or self.faced_lacks:
            states = state.cell_states.get(front, ())
            if any(s not in states for s in self.faced_has) or any(s in states for s in self.faced_lacks):
                return False
        return not self.clear_within or _clear(state, front, self.clear_within, width, free)

    def fire(self, state: WorldState, front: int) -> bool:
        """Apply the effect; True when entity states changed (the caller refreshes its views)."""
        for item, delta in self.deltas:
            state.inventory[item] += delta
        if state.selected != NO_ID and state.inventory[state.selected] == 0:
            state.selected = NO_ID  # nothing left to hold
        states_changed = False
        if self.faced != NO_ID:
            states_changed = state.cell_states.pop(front, None) is not None
            state.counts[state.grid[front]] -= 1
            state.counts[self.faced] += 1
            state.grid[front] = self.faced
        if self.add_faced or self.remove_faced:
            states_changed |= _edit_states(state, front, self.add_faced, self.remove_faced)
        for entity, names in self.add_states:
            states_changed |= _edit_type_states(state, entity, names, ())
        for entity, names in self.remove_states:
            states_changed |= _edit_type_states(state, entity, (), names)
        return states_changed


def _near(state: WorldState, kind: int, distance: int, width: int) -> bool:
    """Whether an entity of type ``kind`` stands within ``distance`` steps (Manhattan) of the agent."""
    row, col = divmod(state.agent, width)
    height = len(state.grid) // width
    for r in range(max(0, row - distance), min(height, row + distance + 1)):
        span = distance - abs(r - row)
        for c in range(max(0, col - span), min(width, col + span + 1)):
            if state.grid[r * width + c] == kind:
                return True
    return False


def _clear(state: WorldState, cell: int, radius: int, width: int, free: int) -> bool:
    """Whether every cell within ``radius`` king moves of ``cell`` (itself included) is free
    space or the agent's own; cells off the map count as not free."""
    row, col = divmod(cell, width)
    height = len(state.grid) // width
    for r in range(row - radius, row + radius + 1):
        for c in range(col - radius, col + radius + 1):
            if not (0 <= r < height and 0 <= c < width):
                return False
            other = r * width + c
            if other != state.agent and state.grid[other] != free:
                return False
    return True


def _edit_states(state: WorldState, cell: int, add: tuple[str, ...], remove: tuple[str, ...]) -> bool:
    old = state.cell_states.get(cell, ())
    new = tuple(sorted((set(old) | set(add)) - set(remove)))
    if new == old:
        return False
    if new:
        state.cell_states[cell] = new
    else:
        del state.cell_states[cell]
    return True


def _edit_type_states(state: WorldState, entity: int, add: tuple[str, ...], remove: tuple[str, ...]) -> bool:
    changed = False
    for cell, kind in enumerate(state.grid):
        if kind == entity:
            changed |= _edit_states(state, cell, add, remove)
    return changed


def compile_rule(rule: RuleSpec, entity_ids: dict[str, int], item_ids: dict[str, int]) -> CompiledRule:
    """Resolve a validated rule's names to the ids the engine uses."""
    when, do = rule.when, rule.do
    at_least = {item_ids[i]: n for i, n in when.at_least.items()}
    for item, delta in do.inventory.items():  # a consumed item must be there to consume
        if delta < 0:
            at_least[item_ids[item]] = max(at_least.get(item_ids[item], 0), -delta)
    return CompiledRule(
        name=rule.name, action=rule.action,
        facing=entity_ids.get(when.facing, NO_ID) if when.facing else NO_ID,
        selected=item_ids[when.selected] if when.selected else NO_ID,
        at_least=tuple(sorted(at_least.items())),
        less_than=tuple((item_ids[i], n) for i, n in when.less_than.items()),
        faced_has=tuple(when.faced_has), faced_lacks=tuple(when.faced_lacks),
        deltas=tuple((item_ids[i], d) for i, d in do.inventory.items() if d),
        faced=entity_ids[do.faced] if do.faced else NO_ID,
        add_faced=tuple(do.add_faced_states), remove_faced=tuple(do.remove_faced_states),
        add_states=tuple((entity_ids[e], tuple(s)) for e, s in do.add_states.items()),
        remove_states=tuple((entity_ids[e], tuple(s)) for e, s in do.remove_states.items()),
        chance=rule.chance, clear_within=when.clear_within or 0, within=when.within or 0,
        beyond=when.beyond or 0,
    )
