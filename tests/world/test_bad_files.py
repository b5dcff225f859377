"""Bad world and novelty files are refused on load with one message naming file, field and
what was expected."""

from __future__ import annotations

import pytest
import yaml

from world_helpers import ROOT
from kb_agent.errors import SourceError
from kb_agent.world import build_world, load_novelty, load_world


def write_world(tmp_path, edit):
    """A copy of the pogostick world file with one edit, in its own domain folder."""
    data = yaml.safe_load((ROOT / "domains/pogostick/world.yaml").read_text())
    edit(data)
    (tmp_path / "world.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return tmp_path


def set_rule(index, part, key, value):
    return lambda d: d["rules"][index][part].__setitem__(key, value)


# fault -> (edit of the pogostick world data, field named, part of the message)
WORLD_FAULTS = {
    "unknown entity in rule": (set_rule(0, "when", "facing", "dragon"),
                               "rules.0.when.facing", "unknown entity type 'dragon'"),
    "unknown item in rule": (set_rule(2, "do", "inventory", {"gold": 1}),
                             "rules.2.do.inventory.gold", "unknown item 'gold'"),
    "unknown action in rule": (lambda d: d["rules"][0].__setitem__("action", "chop"),
                               "rules.0.action", "unknown action 'chop'"),
    "unknown state": (set_rule(0, "when", "faced_has", ["wet"]),
                      "rules.0.when.faced_has", "unknown state 'wet'"),
    "negative count": (lambda d: d["entities"]["tree"].__setitem__("count", -2),
                       "entities.tree.count", "greater than or equal to 0"),
    "map too small": (lambda d: d["map"].update(width=4, height=4), "entities", "map too small"),
    "missing goal": (lambda d: d.pop("goal"), "goal", "Field required"),
    "unknown field": (lambda d: d.__setitem__("weather", "rain"), "weather", "Extra inputs"),
    "goal unknown item": (lambda d: d["goal"].__setitem__("inventory", {"cake": 1}),
                          "goal.inventory.cake", "expected one of the item types"),
    "duplicate item": (lambda d: d["items"].append("stick"), "items", "'stick' appears twice"),
    "engine action": (lambda d: d["actions"].append("forward"), "actions", "provided by the engine"),
    "rule without effect": (lambda d: d["rules"][2].__setitem__("do", {}), "rules.2.do", "does nothing"),
    "faced change without facing": (lambda d: d["rules"][0]["when"].pop("facing"),
                                    "rules.0.when.facing", "must say what it faces"),
    "border missing": (lambda d: d["map"].__setitem__("border", "lava"),
                       "map.border", "expected one of the entity types"),
}


@pytest.mark.parametrize("fault", list(WORLD_FAULTS))
def test_bad_world_file_is_refused(tmp_path, fault):
    edit, field, message = WORLD_FAULTS[fault]
    with pytest.raises(SourceError) as caught:
        load_world(write_world(tmp_path, edit))
    err = caught.value
    assert err.file.endswith("world.yaml") and err.field == field and message in err.message
    assert str(tmp_path) in str(err) and field in str(err)


def test_unreadable_world_files(tmp_path):
    with pytest.raises(SourceError, match="file not found"):
        load_world(tmp_path)
    (tmp_path / "world.yaml").write_text("entities: [unclosed\n")
    with pytest.raises(SourceError, match="not valid YAML"):
        load_world(tmp_path)
    (tmp_path / "world.yaml").write_text("- a list\n")
    with pytest.raises(SourceError, match="expected a mapping"):
        load_world(tmp_path)


GOOD_NOVELTY = {"name": "test", "world": "pogostick", "ground_truth": {"expected_failure": None}}

NOVELTY_FAULTS = {
    "patches missing rule": ({"rules": {"change": {"break_rock": {"when": {"facing": "tree"}}}}},
                             "rules", "does not exist"),
    "removes missing rule": ({"rules": {"remove": ["fly"]}}, "rules", "does not exist"),
    "unknown entity count": ({"counts": {"dragon": 2}}, "counts.dragon", "unknown entity type"),
    "negative count": ({"counts": {"tree": -1}}, "counts.tree", "count >= 0"),
    "entity exists": ({"entities": {"tree": {"count": 1}}}, "entities.tree", "already exists"),
    "item exists": ({"items": ["stick"]}, "items", "already exists"),
    "requires missing": ({"requires": ["dynamite"]}, "requires", "needs novelty 'dynamite'"),
    "wrong world": ({"world": "bakery"}, "world", "patches world 'bakery'"),
    "rule uses unknown item": ({"rules": {"add": [{"name": "x", "action": "break", "when": {"facing": "tree"},
                                                   "do": {"inventory": {"gold": 1}}}]}},
                               "rules.0.do.inventory.gold", "after applying this novelty: unknown item"),
    "too crowded": ({"counts": {"tree": 99}}, "entities", "map too small"),
}


@pytest.mark.parametrize("fault", list(NOVELTY_FAULTS))
def test_bad_novelty_is_refused(tmp_path, fault):
    patch, field, message = NOVELTY_FAULTS[fault]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**GOOD_NOVELTY, **patch}))
    with pytest.raises(SourceError) as caught:
        build_world(ROOT / "domains/pogostick", [path])
    err = caught.value
    assert err.file == str(path) and err.field == field and message in err.message


def test_novelty_file_shape_is_checked(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"name": "x", "world": "pogostick"}))
    with pytest.raises(SourceError, match=r"\[ground_truth\]: Field required"):
        load_novelty(path)
    with pytest.raises(SourceError, match="no such novelty; shipped novelties: axe_to_break"):
        load_novelty("no_such_novelty")
