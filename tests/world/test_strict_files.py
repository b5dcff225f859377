"""Data files hold values of the declared type only, each key once, colours a render can draw;
and every shipped world, novelty, agent.yaml and curriculum still loads under those rules."""

from __future__ import annotations

import pytest
import yaml

from world_helpers import ROOT, with_requirements
from kb_agent.agent.spec import load_agent_spec
from kb_agent.errors import SourceError
from kb_agent.experiments.curriculum import load_curriculum
from kb_agent.resources import shipped_novelties
from kb_agent.world import build_world, load_novelty, load_world

DOMAIN_DIRS = sorted(p.parent for p in (ROOT / "domains").glob("*/world.yaml"))
OWN_NOVELTIES = sorted((ROOT / "domains").glob("*/novelties/*.yaml"))
CURRICULA = sorted(p for folder in ("domains", "examples") for p in (ROOT / folder).rglob("*.yaml")
                   if "stages" in yaml.safe_load(p.read_text()))


def test_the_shipped_files_are_all_found():
    assert len(DOMAIN_DIRS) >= 3 and len(shipped_novelties()) >= 30 and len(CURRICULA) >= 3


@pytest.mark.parametrize("folder", DOMAIN_DIRS, ids=lambda p: p.name)
def test_every_shipped_world_and_agent_file_loads(folder):
    assert load_world(folder).name and load_agent_spec(folder).executors


@pytest.mark.parametrize("name", [*shipped_novelties(), *map(str, OWN_NOVELTIES)])
def test_every_shipped_novelty_loads_and_applies(name):
    novelty = load_novelty(name)
    assert build_world(novelty.world, [*with_requirements(novelty.name)[:-1], name]).novelties[-1] == novelty.name


@pytest.mark.parametrize("path", CURRICULA, ids=lambda p: p.name)
def test_every_shipped_curriculum_loads(path):
    assert load_curriculum(path).stages


def pogostick_world(tmp_path, edit):
    data = yaml.safe_load((ROOT / "domains/pogostick/world.yaml").read_text())
    edit(data)
    (tmp_path / "world.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    return tmp_path


def entity(name, key, value):
    return lambda d: d["entities"][name].__setitem__(key, value)


# fault -> (edit of the pogostick world data, field named, part of the message)
WRONG_TYPES = {
    "count true": (entity("tree", "count", True), "entities.tree.count", "valid integer (got True)"),
    "count text": (entity("tree", "count", "3"), "entities.tree.count", "valid integer (got '3')"),
    "count float": (entity("tree", "count", 3.0), "entities.tree.count", "valid integer"),
    "approachable text": (entity("wall", "approachable", "no"), "entities.wall.approachable",
                          "valid boolean (got 'no')"),
    "approachable number": (entity("wall", "approachable", 0), "entities.wall.approachable", "valid boolean"),
    "max_steps true": (lambda d: d.__setitem__("max_steps", True), "max_steps", "valid integer (got True)"),
    "map width text": (lambda d: d["map"].__setitem__("width", "12"), "map.width", "valid integer"),
    "goal count true": (lambda d: d["goal"].__setitem__("inventory", {"pogo_stick": True}),
                        "goal.inventory.pogo_stick", "valid integer"),
    "name number": (lambda d: d.__setitem__("name", 7), "name", "valid string"),
    "chance text": (lambda d: d["rules"][0].__setitem__("chance", "0.5"), "rules.0.chance", "valid number"),
    "colour 340": (entity("tree", "color", [34, 340, 34]), "entities.tree.color.1", "less than or equal to 255"),
    "colour negative": (entity("tree", "color", [-1, 0, 0]), "entities.tree.color.0", "greater than or equal to 0"),
    "colour true": (entity("tree", "color", [True, 0, 0]), "entities.tree.color.0", "valid integer"),
    "colour of two": (entity("tree", "color", [1, 2]), "entities.tree.color.2", "Field required"),
}


@pytest.mark.parametrize("fault", list(WRONG_TYPES))
def test_a_world_value_of_the_wrong_type_is_refused(tmp_path, fault):
    edit, field, message = WRONG_TYPES[fault]
    with pytest.raises(SourceError) as caught:
        load_world(pogostick_world(tmp_path, edit))
    assert caught.value.field == field and message in caught.value.message, caught.value


def test_a_float_field_takes_an_integer(tmp_path):
    world = load_world(pogostick_world(tmp_path, lambda d: d["rules"][0].__setitem__("chance", 1)))
    assert world.rules[0].chance == 1.0 and world.entities["tree"].color == (34, 139, 34)


GOOD_NOVELTY = {"name": "test", "world": "pogostick", "ground_truth": {"expected_failure": None}}

NOVELTY_TYPES = {
    "counts true": ({"counts": {"tree": True}}, "counts.tree", "valid integer (got True)"),
    "counts text": ({"counts": {"tree": "3"}}, "counts.tree", "valid integer (got '3')"),
    "new entity count true": ({"entities": {"rock": {"count": True}}}, "entities.rock.count", "valid integer"),
    "change approachable text": ({"entity_changes": {"tree": {"approachable": "no"}}},
                                 "entity_changes.tree.approachable", "valid boolean (got 'no')"),
    "change colour 300": ({"entity_changes": {"tree": {"color": [0, 300, 0]}}},
                          "entity_changes.tree.color.1", "less than or equal to 255"),
    "requires a name": ({"requires": "fire"}, "requires", "valid list"),
    "changed chance true": ({"rules": {"change": {"break_tree": {"chance": True}}}},
                            "rules.change.break_tree.chance", "valid number"),
}


@pytest.mark.parametrize("fault", list(NOVELTY_TYPES))
def test_a_novelty_value_of_the_wrong_type_is_refused(tmp_path, fault):
    patch, field, message = NOVELTY_TYPES[fault]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**GOOD_NOVELTY, **patch}))
    with pytest.raises(SourceError) as caught:
        load_novelty(path)
    assert caught.value.file == str(path) and caught.value.field == field and message in caught.value.message


def test_a_changed_rule_of_the_wrong_type_is_refused_once_applied(tmp_path):
    path = tmp_path / "bad.yaml"  # a rule change's keys are free-form: the patched world is checked
    path.write_text(yaml.safe_dump({**GOOD_NOVELTY, "rules": {"change": {"break_tree": {
        "do": {"inventory": {"tree_log": True}}}}}}))
    with pytest.raises(SourceError, match=r"\[rules\.\d+\.do\.inventory\.tree_log\]: after applying this novelty: "
                                          "Input should be a valid integer"):
        build_world("pogostick", [path])


@pytest.mark.parametrize("stage, field", [("{novelty: fire, episodes: yes}", "stages.0.episodes"),
                                          ("{novelty: fire, confirm: '20'}", "stages.0.confirm"),
                                          ("{novelty: 3}", "stages.0.novelty"),
                                          ("{novelty: ''}", "stages.0.novelty")])
def test_a_curriculum_value_of_the_wrong_type_is_refused(tmp_path, stage, field):
    path = tmp_path / "curriculum.yaml"
    path.write_text(f"domain: pogostick\nstages:\n  - {stage}\n")
    with pytest.raises(SourceError) as caught:
        load_curriculum(path)
    assert caught.value.field == field, caught.value


def test_a_sweep_setting_of_the_wrong_type_is_refused(tmp_path):
    path = tmp_path / "curriculum.yaml"
    path.write_text("domain: pogostick\nstages:\n  - novelty: fire\nsweep: {methods: [her], seeds: yes}\n")
    with pytest.raises(SourceError, match=r"\[sweep\.seeds\]: Input should be a valid integer"):
        load_curriculum(path)


def test_an_agent_file_value_of_the_wrong_type_is_refused(tmp_path):
    text = (ROOT / "domains/pogostick/agent.yaml").read_text()
    assert "  entities: 12" in text
    (tmp_path / "agent.yaml").write_text(text.replace("  entities: 12", "  entities: true"))
    with pytest.raises(SourceError, match=r"\[placeholders\.entities\]: Input should be a valid integer"):
        load_agent_spec(tmp_path)


def test_a_key_given_twice_names_file_line_and_key(tmp_path):
    text = (ROOT / "domains/pogostick/world.yaml").read_text()
    assert "\nmax_steps: 300\n" in text
    before = text[:text.index("\nmax_steps: 300\n")].count("\n") + 2  # the line of the first max_steps
    (tmp_path / "world.yaml").write_text(text.replace("\nmax_steps: 300\n", "\nmax_steps: 300\nmax_steps: 30\n"))
    with pytest.raises(SourceError) as caught:
        load_world(tmp_path)
    err = caught.value
    assert err.file == str(tmp_path / "world.yaml") and err.line == before + 1
    assert f"key 'max_steps' given twice in one mapping (first on line {before})" in err.message


@pytest.mark.parametrize("text, line, field", [
    ("name: x\nentities:\n  tree:\n    count: 3\n    glyph: T\n    count: 5\n", 6, "entities.tree"),
    ("stages:\n  - novelty: fire\n    episodes: 1\n    episodes: 2\n", 4, "stages.0"),
    ("a: {b: 1, 'b': 2}\n", 1, "a"),  # quoted or not, the same key
])
def test_a_nested_key_given_twice_is_refused(tmp_path, text, line, field):
    path = tmp_path / "file.yaml"
    path.write_text(text)
    with pytest.raises(SourceError, match="given twice") as caught:
        load_novelty(path)
    assert (caught.value.line, caught.value.field) == (line, field)


def test_a_merged_key_may_be_overridden(tmp_path):
    path = tmp_path / "novelty.yaml"
    path.write_text("name: x\nworld: pogostick\nground_truth: {expected_failure: null}\n"
                    "entities:\n  rock: &rock {count: 1, glyph: R}\n  pebble:\n    <<: *rock\n    glyph: p\n")
    novelty = load_novelty(path)
    assert (novelty.entities["pebble"].glyph, novelty.entities["pebble"].count) == ("p", 1)
