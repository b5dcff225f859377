"""How a novelty argument is found and what its stage is called: a path when it holds a '/' or
ends in .yaml (or is a file here no novelty is named after), else a name, looked up in the
domain folder's own novelties/ first, then among the shipped ones; a stage is named by the
file's stem, as one safe folder name."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from world_helpers import ROOT
from kb_agent.cli import main
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments.curriculum import Stage, from_novelties, load_curriculum
from kb_agent.experiments.rundir import stage_dir
from kb_agent.resources import NOVELTIES, novelty_file
from kb_agent.world import build_world, load_novelty

SHIPPED_LOGS = ROOT / "novelties" / "double_logs.yaml"


def novelty_named(path: Path, name: str) -> Path:
    """A copy of the shipped double_logs novelty whose file says it is ``name``."""
    data = yaml.safe_load(SHIPPED_LOGS.read_text())
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({**data, "name": name}))
    return path


def one_line(capsys, code: int) -> str:
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    return err


def test_an_empty_novelty_name_is_refused_before_anything_is_written(capsys, tmp_path):
    run_dir = tmp_path / "run"
    with pytest.raises(SystemExit) as exit_:
        main(["run", "pogostick", "--novelty", "", "--run-dir", str(run_dir)])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and len(err.splitlines()) == 1
    assert "--novelty: expected a novelty's name or the path of a .yaml file, got ''" in err
    assert not run_dir.exists()
    with pytest.raises(KBAgentError, match="empty name"):
        from_novelties("pogostick", ["axe_to_break", " "])
    with pytest.raises(SourceError, match="empty name"):
        novelty_file("")


def test_an_empty_novelty_option_is_refused_by_the_parser(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit_:
        main(["demo", "--novelty", ""])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and "--novelty: expected a novelty's name" in err and len(err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_an_empty_novelty_in_a_curriculum_is_refused(tmp_path):
    path = tmp_path / "curriculum.yaml"
    path.write_text("domain: pogostick\nstages:\n  - novelty: ' '\n")
    with pytest.raises(SourceError, match=r"curriculum.yaml \[stages.0.novelty\]: .*empty name"):
        load_curriculum(path)


@pytest.mark.parametrize("given", ["fire.yaml", "some/dir/fire.yaml", "x/novelties/fire.yaml"])
def test_a_missing_path_is_not_taken_for_the_shipped_novelty_of_its_name(tmp_path, monkeypatch, given):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SourceError, match="file not found .*given by its name alone, fire") as caught:
        novelty_file(given)
    assert caught.value.file == given


def test_a_path_is_the_file_it_names_even_where_a_novelty_has_its_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    novelty_named(tmp_path / "fire.yaml", "my_fire")
    novelty_named(tmp_path / "some/dir/fire.yaml", "deep_fire")
    assert load_novelty("fire.yaml").name == "my_fire"
    assert load_novelty("some/dir/fire.yaml").name == "deep_fire"
    assert novelty_file("novelties/fire.yaml") == NOVELTIES / "fire.yaml"  # as the docs write it


def test_a_name_that_is_also_a_file_here_is_ambiguous(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    novelty_named(tmp_path / "fire", "my_fire")
    with pytest.raises(SourceError, match="ambiguous: .* write ./fire for the file"):
        novelty_file("fire")
    assert load_novelty("./fire").name == "my_fire"
    novelty_named(tmp_path / "mine", "mine")  # no novelty has this name: the file is meant
    assert novelty_file("mine") == Path("mine")


@pytest.mark.parametrize("novelty, label", [(None, "initial"), ("fire", "fire"), ("some/dir/y.yaml", "y"),
                                            ("../../x y.yaml", "x_y"), ("/tmp/a.b.yml", "a_b"),
                                            ("..", "__"), ("a/..yaml", "_")])
def test_a_stage_is_named_by_the_file_stem_as_one_safe_folder(tmp_path, novelty, label):
    assert Stage(novelty=novelty).label == label
    folder = stage_dir(tmp_path, 1, Stage(novelty=novelty).label)
    assert folder.parent == tmp_path / "knowledge" and folder.name == f"01_{label}"


def own_domain(tmp_path: Path) -> Path:
    """A copy of the pogostick domain with novelties of its own: one shadowing a shipped name."""
    folder = tmp_path / "domain"
    shutil.copytree(ROOT / "domains" / "pogostick", folder)
    novelty_named(folder / "novelties" / "double_logs.yaml", "own_logs")
    novelty_named(folder / "novelties" / "mine.yaml", "mine")
    return folder


def test_a_name_is_looked_up_in_the_domains_own_novelties_first(tmp_path):
    folder = own_domain(tmp_path)
    assert build_world(folder, ["mine"]).novelties == ["mine"]
    assert build_world(folder, ["double_logs"]).novelties == ["own_logs"]
    assert build_world(folder, ["axe_to_break"]).novelties == ["axe_to_break"]  # else the shipped one
    assert build_world("pogostick", ["double_logs"]).novelties == ["double_logs"]
    with pytest.raises(SourceError, match=re.escape(f"no such novelty in {folder / 'novelties'}/ (") + r"[^)]*\bmine\b[^)]*\); shipped novelties: "):
        novelty_file("nope", folder)


def test_a_curriculum_finds_its_domains_own_novelties(tmp_path):
    path = tmp_path / "curriculum.yaml"
    path.write_text(f"domain: {own_domain(tmp_path)}\nstages:\n  - novelty: mine\n")
    assert load_curriculum(path).stages[0].label == "mine"
