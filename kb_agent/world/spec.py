"""The world file format: pydantic models a `world.yaml` is validated into on load.

A world is data: map size, entity types and counts, item types, action names and the rules
that say when an action does something and what it does. `load_world` reads a domain
folder's `world.yaml` and refuses a bad file with one `SourceError` naming the file, the
field and what was expected. The engine (:mod:`kb_agent.world.rules`) interprets the rules.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, Strict

from kb_agent.datafiles import FrozenModel, read_yaml, validate
from kb_agent.errors import SourceError

MAX_SIDE = 200  # cells per map side: a 200 x 200 map already takes ~5 ms a reset
# Actions the engine itself provides; world files must not redefine them.
NAVIGATION_ACTIONS = ("forward", "left", "right")
MACRO_PREFIXES = ("approach ", "select ")

_Channel = Annotated[int, Field(ge=0, le=255)]
# RGB, each component 0..255 (the rgb_array render is uint8); a YAML list is taken as the
# tuple (strict mode alone wants a tuple), its components stay strict integers
Color = Annotated[tuple[_Channel, _Channel, _Channel], Strict(False)]


class EntitySpec(FrozenModel):
    """One entity type that can stand on the map (it blocks movement unless it is free space)."""

    count: int = Field(0, ge=0, description="how many a new map holds")
    near: str | None = Field(None, description="placed on every free cell beside this entity type")
    approachable: bool = Field(True, description="gets an `approach <entity>` action")
    moves: Literal["random_walk"] | None = Field(None, description=(
        "how each one moves after every env step: random_walk takes one step to a random free "
        "neighbouring cell (or stays where there is none)"))
    glyph: str = Field("?", min_length=1, max_length=1, description="character in the ansi render")
    color: Color = Field((128, 128, 128), description="RGB in the rgb_array render, each 0..255")


class Condition(FrozenModel):
    """When a rule applies. Every field left out holds trivially."""

    facing: str | None = Field(None, description="entity type in front of the agent")
    selected: str | None = Field(None, description="item the agent has selected")
    at_least: dict[str, int] = Field(default_factory=dict, description="item -> minimum count")
    less_than: dict[str, int] = Field(default_factory=dict, description="item -> count it must stay under")
    faced_has: list[str] = Field(default_factory=list, description="states the faced entity must have")
    faced_lacks: list[str] = Field(default_factory=list, description="states the faced entity must not have")
    within: int | None = Field(None, ge=1, le=MAX_SIDE, description=(
        "the `facing` entity type need only be this many steps away (Manhattan), not in front: "
        "an action that works at a distance (across a counter, say)"))
    beyond: int | None = Field(None, ge=1, le=MAX_SIDE, description=(
        "with `within` only: no entity of the `facing` type stands this many steps away or "
        "closer (Manhattan), so one must be further off, up to `within` (at arm's length, say)"))
    clear_within: int | None = Field(None, ge=1, le=MAX_SIDE, description=(
        "every cell within this many steps of the faced cell (king moves) is free space, the "
        "agent's own cell excepted: room to place something"))


class Effect(FrozenModel):
    """What a rule does when it fires. Negative inventory changes also act as requirements."""

    inventory: dict[str, int] = Field(default_factory=dict, description="item -> change in count")
    faced: str | None = Field(None, description="entity type the faced cell becomes (free space removes it)")
    add_faced_states: list[str] = Field(default_factory=list)
    remove_faced_states: list[str] = Field(default_factory=list)
    add_states: dict[str, list[str]] = Field(
        default_factory=dict, description="entity type -> states every one of them gains")
    remove_states: dict[str, list[str]] = Field(
        default_factory=dict, description="entity type -> states every one of them loses")


class RuleSpec(FrozenModel):
    """A named rule of one action: the first rule of an action whose condition holds fires."""

    name: str = Field(min_length=1)
    action: str = Field(min_length=1)
    when: Condition = Field(default_factory=Condition)
    do: Effect
    chance: float = Field(1.0, gt=0.0, le=1.0, description=(
        "probability the rule fires where its condition holds, drawn from the episode's seeded "
        "stream; on a miss the action's next rule is tried"))


class RoomsSpec(FrozenModel):
    """Rooms side by side: dividers of the border's type split the map into ``count`` rooms
    of (about) equal width, each divider with one doorway at a seeded row."""

    count: int = Field(2, ge=2, le=MAX_SIDE // 3)
    door: str | None = Field(None, description=(
        "entity type standing in each doorway (it blocks until something removes it); null: "
        "the doorway is free space"))


class MapSpec(FrozenModel):
    """Map size and the two structural entity types: free space and the border."""

    width: int = Field(12, ge=3, le=MAX_SIDE)
    height: int = Field(12, ge=3, le=MAX_SIDE)
    free: str = "air"
    border: str = "wall"
    rooms: RoomsSpec | None = None


class StartSpec(FrozenModel):
    """How a new episode starts when reset options do not say otherwise."""

    facing: str | None = Field(None, description="entity type in front of the agent; null: anything")
    inventory: dict[str, int] = Field(default_factory=dict, description="item -> count")


class GoalSpec(FrozenModel):
    """The task goal: minimum inventory counts (terminated=True once all hold)."""

    inventory: dict[str, int] = Field(min_length=1)


class WorldSpec(FrozenModel):
    """A whole world: what the simulator does, after any novelties were applied."""

    name: str = Field(min_length=1)
    description: str = ""
    map: MapSpec = Field(default_factory=MapSpec)
    entities: dict[str, EntitySpec]
    items: list[str]
    actions: list[str]
    states: list[str] = Field(default_factory=list, description="entity states rules may use")
    rules: list[RuleSpec]
    start: StartSpec = Field(default_factory=StartSpec)
    goal: GoalSpec
    max_steps: int = Field(300, ge=1)
    novelties: list[str] = Field(default_factory=list, description="novelties applied, in order")


def parse_world(data: dict[str, Any], file: str) -> WorldSpec:
    """Validate raw world data (shape, then cross references); SourceError on the first fault."""
    spec = validate(WorldSpec, data, file)
    check_world(spec, file)
    return spec


def load_world(domain_dir: str | Path) -> WorldSpec:
    """The validated world of a domain folder (its `world.yaml`)."""
    path = Path(domain_dir) / "world.yaml"
    return parse_world(read_yaml(path), str(path))


def check_world(spec: WorldSpec, file: str) -> None:
    """Cross-reference checks pydantic cannot do: every name used must be declared."""
    def fail(field: str, message: str) -> None:
        raise SourceError(message, file=file, field=field)

    _check_unique(spec, fail)
    _check_entities(spec, fail)
    for action in spec.actions:
        if action in NAVIGATION_ACTIONS or action.startswith(MACRO_PREFIXES):
            fail("actions", f"{action!r} is provided by the engine; expected a new action name")
    for i, rule in enumerate(spec.rules):
        _check_rule(rule, f"rules.{i}", spec, fail)
    _check_goal_and_start(spec, fail)
    _check_capacity(spec, fail)


def _check_entities(spec: WorldSpec, fail) -> None:
    entities = list(spec.entities)
    for role in ("free", "border"):
        name = getattr(spec.map, role)
        if name not in spec.entities:
            fail(f"map.{role}", f"expected one of the entity types {entities}, got {name!r}")
        if spec.entities[name].count:
            fail(f"entities.{name}.count", f"the {role} entity's count is derived from the map; leave it out")
        if spec.entities[name].moves or spec.entities[name].near:
            fail(f"entities.{name}", f"the {role} entity stays where the map puts it; leave out moves and near")
    rooms = spec.map.rooms
    if rooms is not None and rooms.door is not None and rooms.door not in spec.entities:
        fail("map.rooms.door", f"expected one of the entity types {entities}, got {rooms.door!r}")
    if rooms is not None and spec.map.width - 2 - (rooms.count - 1) < 2 * rooms.count:
        fail("map.rooms.count", f"{rooms.count} rooms need a map at least {3 * rooms.count + 1} wide, "
                                f"got {spec.map.width}")
    for name, entity in spec.entities.items():
        if entity.near is not None and entity.near not in spec.entities:
            fail(f"entities.{name}.near", f"expected one of the entity types {entities}, got {entity.near!r}")
        if entity.near is not None and entity.count:
            fail(f"entities.{name}.count", "an entity placed 'near' another gets no count; leave it out")


def _check_goal_and_start(spec: WorldSpec, fail) -> None:
    entities, items = list(spec.entities), list(spec.items)
    for item, count in spec.goal.inventory.items():
        if item not in items:
            fail(f"goal.inventory.{item}", f"expected one of the item types {items}")
        if count < 1:
            fail(f"goal.inventory.{item}", f"expected a count of at least 1, got {count}")
    if spec.start.facing is not None and spec.start.facing not in entities:
        fail("start.facing", f"expected one of the entity types {entities}, got {spec.start.facing!r}")
    for item, count in spec.start.inventory.items():
        if item not in items or count < 0:
            fail(f"start.inventory.{item}", f"expected an item of {items} with a count >= 0, "
                                            f"got {count}")


def _check_unique(spec: WorldSpec, fail) -> None:
    for field, names in (("items", spec.items), ("actions", spec.actions), ("states", spec.states),
                         ("rules", [rule.name for rule in spec.rules])):
        seen: list[str] = []
        for name in names:
            if name in seen:
                fail(field, f"expected unique names, {name!r} appears twice")
            seen.append(name)
        if any(" " in name for name in names):
            fail(field, "expected names without spaces")
    if any(" " in name for name in spec.entities):
        fail("entities", "expected names without spaces")


def _check_rule(rule: RuleSpec, where: str, spec: WorldSpec, fail) -> None:
    entities, items, states = list(spec.entities), list(spec.items), list(spec.states)

    def known(value: str | None, names: list[str], field: str, kind: str) -> None:
        if value is not None and value not in names:
            fail(f"{where}.{field}", f"unknown {kind} {value!r} in rule {rule.name!r}; "
                                     f"expected one of {names}")

    if rule.action not in spec.actions:
        fail(f"{where}.action", f"unknown action {rule.action!r} in rule {rule.name!r}; "
                                f"expected one of {spec.actions}")
    known(rule.when.facing, entities, "when.facing", "entity type")
    known(rule.when.selected, items, "when.selected", "item")
    known(rule.do.faced, entities, "do.faced", "entity type")
    for field in ("at_least", "less_than"):
        for item, count in getattr(rule.when, field).items():
            known(item, items, f"when.{field}.{item}", "item")
            if count < 0:
                fail(f"{where}.when.{field}.{item}", f"expected a count >= 0, got {count}")
    for item in rule.do.inventory:
        known(item, items, f"do.inventory.{item}", "item")
    for field in ("faced_has", "faced_lacks"):
        for state in getattr(rule.when, field):
            known(state, states, f"when.{field}", "state")
    for field in ("add_faced_states", "remove_faced_states"):
        for state in getattr(rule.do, field):
            known(state, states, f"do.{field}", "state")
    for field in ("add_states", "remove_states"):
        for entity, names in getattr(rule.do, field).items():
            known(entity, entities, f"do.{field}", "entity type")
            for state in names:
                known(state, states, f"do.{field}.{entity}", "state")
    if rule.when.within is not None:
        if rule.when.facing is None:
            fail(f"{where}.when.within", f"rule {rule.name!r} works within a distance of something: "
                                         "say what, under when.facing")
        if rule.do.faced or rule.do.add_faced_states or rule.do.remove_faced_states or \
                rule.when.faced_has or rule.when.faced_lacks:
            fail(f"{where}.when.within", f"rule {rule.name!r} works at a distance, so it cannot test or "
                                         "change the faced cell")
    if rule.when.beyond is not None:
        if rule.when.within is None:
            fail(f"{where}.when.beyond", f"rule {rule.name!r} needs nothing closer than a distance: "
                                         "say how far it may be, under when.within")
        elif rule.when.beyond >= rule.when.within:
            fail(f"{where}.when.beyond", f"rule {rule.name!r} can never hold: beyond "
                                         f"({rule.when.beyond}) must be less than within ({rule.when.within})")
    if rule.do.faced is not None and rule.when.facing is None:
        fail(f"{where}.when.facing", f"rule {rule.name!r} changes the faced cell, "
                                     "so it must say what it faces")
    if rule.do == Effect():
        fail(f"{where}.do", f"rule {rule.name!r} does nothing; expected at least one effect")


def _check_capacity(spec: WorldSpec, fail) -> None:
    interior = (spec.map.width - 2) * (spec.map.height - 2)
    placed = sum(entity.count for entity in spec.entities.values()) + 1  # + the agent
    if placed > interior:
        fail("entities", f"map too small: {placed - 1} entities and the agent need {placed} cells, "
                         f"the {spec.map.width}x{spec.map.height} map has {interior} inside its border")
