"""Novelties as data: a `novelties/<name>.yaml` file is a patch on a world plus its ground truth.

A patch adds entity types (with counts), items, actions and states, changes the counts and
other fields (how they move, ...) of existing entity types, and adds, changes or removes
rules by name. Added rules go before the rules already there, so a novelty's rule takes
precedence over the base rule of the same action. `ground_truth` says what the novelty
makes new; scoring may read it, the agent never does. Novelties stack: `apply_novelty`
patches a world that may already carry others.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from kb_agent.errors import SourceError
from kb_agent.datafiles import FrozenModel, read_yaml, validate
from kb_agent.resources import novelty_file
from kb_agent.world.spec import Color, EntitySpec, RoomsSpec, RuleSpec, WorldSpec, parse_world


class EntityChange(FrozenModel):
    """A change to an existing entity type: each field given replaces the type's own, null
    puts back the default (``moves: null``: it stands still again). The fields of EntitySpec."""

    count: int | None = Field(None, ge=0)
    near: str | None = None
    approachable: bool | None = None
    moves: Literal["random_walk"] | None = None
    glyph: str | None = Field(None, min_length=1, max_length=1)
    color: Color | None = None


class RuleChange(FrozenModel):
    """A change to an existing rule: the keys given replace the rule's keys (null deletes one)."""

    action: str | None = None
    when: dict[str, Any] = Field(default_factory=dict)
    do: dict[str, Any] = Field(default_factory=dict)
    chance: float | None = Field(None, gt=0.0, le=1.0)


class RulePatch(FrozenModel):
    """How a novelty edits the rule list."""

    add: list[RuleSpec] = Field(default_factory=list)
    change: dict[str, RuleChange] = Field(default_factory=dict)
    remove: list[str] = Field(default_factory=list)


class OperatorTruth(FrozenModel):
    """The operator a learner should write back for this novelty, as PDDL literals, for
    scoring write-back (precision and recall); never shown to the agent."""

    preconditions: list[str] = Field(default_factory=list, description="literals it must test")
    effects: list[str] = Field(default_factory=list, description="effects it must have")
    side_effects: list[str] = Field(default_factory=list, description="true effects it may also have")


class GroundTruth(FrozenModel):
    """What the novelty makes new, for scoring a diagnosis; never shown to the agent."""

    new_entities: list[str] = Field(default_factory=list)
    changed_entities: list[str] = Field(default_factory=list, description="entity types patched by entity_changes")
    new_items: list[str] = Field(default_factory=list)
    new_actions: list[str] = Field(default_factory=list)
    new_states: list[str] = Field(default_factory=list)
    added_rules: list[str] = Field(default_factory=list)
    changed_rules: list[str] = Field(default_factory=list)
    removed_rules: list[str] = Field(default_factory=list)
    expected_failure: str | None = Field(
        None, description="operator of the domain's plan that fails; null: none fails")
    failure_kind: Literal["precondition", "missing_effect", "unexpected_effect", "none"] = "precondition"
    solution: list[str] = Field(
        default_factory=list, description="env actions that recover from the failure state")
    learned_operator: OperatorTruth | None = None
    notes: str = ""


class Novelty(FrozenModel):
    """One validated novelty file."""

    name: str = Field(min_length=1)
    description: str = ""
    world: str = Field(min_length=1, description="name of the world it patches")
    requires: list[str] = Field(default_factory=list, description="novelties that must be applied before")
    entities: dict[str, EntitySpec] = Field(default_factory=dict, description="new entity types")
    counts: dict[str, int] = Field(default_factory=dict, description="new counts of existing entity types")
    entity_changes: dict[str, EntityChange] = Field(default_factory=dict, description=(
        "existing entity types -> the fields that change (e.g. {X: {moves: random_walk}})"))
    items: list[str] = Field(default_factory=list)
    actions: list[str] = Field(default_factory=list)
    states: list[str] = Field(default_factory=list)
    rules: RulePatch = Field(default_factory=RulePatch)
    rooms: RoomsSpec | None = Field(None, description="the map splits into rooms (see the world file's map.rooms)")
    ground_truth: GroundTruth
    source: str = Field("", description="file it was read from (set on load)")


def load_novelty(name_or_path: str | Path, domain: str | Path | None = None) -> Novelty:
    """The validated novelty of a name or a path (found by :func:`~kb_agent.resources.novelty_file`:
    a name in the domain folder's own ``novelties/`` first, then among the shipped ones)."""
    path = novelty_file(name_or_path, domain)
    return validate(Novelty, {**read_yaml(path), "source": str(path)}, str(path))


def apply_novelty(world: WorldSpec, novelty: Novelty) -> WorldSpec:
    """The world with the novelty's patch applied, validated again as a whole."""
    file = novelty.source or novelty.name

    def fail(field: str, message: str) -> None:
        raise SourceError(message, file=file, field=field)

    if novelty.world != world.name:
        fail("world", f"patches world {novelty.world!r}, but the world is {world.name!r}")
    for required in novelty.requires:
        if required not in world.novelties:
            fail("requires", f"needs novelty {required!r} applied before it; applied: {world.novelties}")
    data = world.model_dump()
    _patch_names(data, novelty, fail)
    data["rules"] = _patch_rules(data["rules"], novelty.rules, fail)
    if novelty.rooms is not None:
        data["map"]["rooms"] = novelty.rooms.model_dump()
    data["novelties"] = [*world.novelties, novelty.name]
    try:
        return parse_world(data, file)
    except SourceError as err:
        raise SourceError(f"after applying this novelty: {err.message}", file=file, field=err.field) from None


def _patch_names(data: dict[str, Any], novelty: Novelty, fail) -> None:
    for name, entity in novelty.entities.items():
        if name in data["entities"]:
            fail(f"entities.{name}", f"entity type {name!r} already exists; change its count under 'counts'")
        data["entities"][name] = entity.model_dump()
    for name, count in novelty.counts.items():
        if name not in data["entities"]:
            fail(f"counts.{name}", f"unknown entity type {name!r}; expected one of {list(data['entities'])}")
        if count < 0:
            fail(f"counts.{name}", f"expected a count >= 0, got {count}")
        data["entities"][name]["count"] = count
    for name, change in novelty.entity_changes.items():
        if name not in data["entities"]:
            fail(f"entity_changes.{name}", f"unknown entity type {name!r}; expected one of {list(data['entities'])}")
        if "count" in change.model_fields_set and name in novelty.counts:
            fail(f"entity_changes.{name}.count", f"the count of {name!r} is also given under 'counts'; give it once")
        if not change.model_fields_set:
            fail(f"entity_changes.{name}", "expected at least one field to change")
        for key in change.model_fields_set:
            value = getattr(change, key)
            data["entities"][name][key] = EntitySpec.model_fields[key].default if value is None else value
    for field in ("items", "actions", "states"):
        for name in getattr(novelty, field):
            if name in data[field]:
                fail(field, f"{name!r} already exists in the world's {field}")
            data[field].append(name)


def _patch_rules(rules: list[dict[str, Any]], patch: RulePatch, fail) -> list[dict[str, Any]]:
    by_name = {rule["name"]: rule for rule in rules}
    for name in [*patch.change, *patch.remove]:
        if name not in by_name:
            fail("rules", f"patches rule {name!r}, which does not exist; rules: {list(by_name)}")
    for name, change in patch.change.items():
        rule = by_name[name]
        if change.action is not None:
            rule["action"] = change.action
        if change.chance is not None:
            rule["chance"] = change.chance
        for part in ("when", "do"):
            for key, value in getattr(change, part).items():
                if value is None:
                    rule[part].pop(key, None)
                else:
                    rule[part][key] = value
    kept = [rule for rule in rules if rule["name"] not in patch.remove]
    return [rule.model_dump() for rule in patch.add] + kept
