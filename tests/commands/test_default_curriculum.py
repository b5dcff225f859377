"""`kb-agent demo` and `kb-agent bench agent` without --novelty run the shipped default
curriculum (kb_agent/data/curricula/paper.yaml), not a list written into their code."""

from __future__ import annotations

import pytest

from kb_agent.cli import main
from kb_agent.experiments.curriculum import default_curriculum, load_curriculum
from kb_agent.resources import DEFAULT_CURRICULUM
from tests.conftest import ROOT


class Started(Exception):
    """Raised in place of a run, with the curriculum it was given."""


@pytest.fixture
def started(monkeypatch):
    def run_curriculum(curriculum, *args, **kwargs):
        raise Started(curriculum)

    monkeypatch.setattr("kb_agent.experiments.runner.run_curriculum", run_curriculum)


def test_the_default_is_the_papers_curriculum():
    shipped = default_curriculum()
    example = load_curriculum(ROOT / "examples" / "curricula" / "paper.yaml")
    assert DEFAULT_CURRICULUM.is_file() and shipped.novelties() == example.novelties()
    assert shipped.domain_dir().resolve() == example.domain_dir().resolve()


@pytest.mark.parametrize("command", [["demo", "--run-dir"], ["bench", "agent", "--out"]])
def test_a_command_without_novelty_runs_the_default_curriculum(command, started, tmp_path):
    shipped = default_curriculum()
    with pytest.raises(Started) as run:
        main(["--debug", *command, str(tmp_path / "run")])
    curriculum = run.value.args[0]
    assert curriculum.domain == shipped.domain and curriculum.novelties() == shipped.novelties()
    assert curriculum.stages[0].novelty is None and len(curriculum.stages) == len(shipped.novelties()) + 1


@pytest.mark.parametrize("command", [["demo"], ["bench", "agent"]])
def test_the_help_names_the_default_novelties(command, capsys):
    with pytest.raises(SystemExit):
        main([*command, "-h"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert f"(default: {' '.join(default_curriculum().novelties())})" in help_text


@pytest.mark.parametrize("path", sorted((ROOT / "examples" / "curricula").glob("*.yaml")), ids=lambda p: p.stem)
def test_every_example_curriculum_is_one_a_run_takes(path):
    from kb_agent.experiments.runner import RunConfig, check_run

    check_run(load_curriculum(path), RunConfig())  # every stage's world builds, the agent meets it
