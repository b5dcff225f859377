"""Curricula where novelties go away: a stage that removes one brings the world before it
back, in files (``remove:``) and on the command line (``--remove NAME``, ``--novelty=-NAME``)."""

from __future__ import annotations

import pytest

from kb_agent.cli import build_parser
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments.curriculum import from_novelties, load_curriculum


def test_a_removal_stage_takes_its_novelty_out_of_those_in_force():
    curriculum = from_novelties("pogostick", ["axe_to_break", "dynamite", "-axe_to_break", "-dynamite"])
    assert [s.label for s in curriculum.stages] == ["initial", "axe_to_break", "dynamite", "without_axe_to_break",
                                                    "without_dynamite"]
    assert [curriculum.novelties_at(i) for i in range(5)] == [[], ["axe_to_break"], ["axe_to_break", "dynamite"],
                                                              ["dynamite"], []]


def test_removing_what_is_not_in_force_is_refused():
    with pytest.raises(KBAgentError, match=r"removes 'fire', which is not in force there \(in force: axe_to_break\)"):
        from_novelties("pogostick", ["axe_to_break", "-fire"])


def test_a_curriculum_file_removes_by_name_and_a_stage_does_one_thing(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("domain: pogostick\nstages:\n  - novelty: fire\n  - remove: fire\n")
    assert load_curriculum(path).novelties_at(1) == []
    path.write_text("domain: pogostick\nstages:\n  - novelty: fire\n    remove: fire\n")
    with pytest.raises(SourceError, match="adds a novelty or removes one, not both"):
        load_curriculum(path)


def test_the_command_line_keeps_removals_in_order_with_novelties():
    args = build_parser(["run"]).parse_args(["run", "pogostick", "--novelty", "axe_to_break", "--remove",
                                             "axe_to_break", "--novelty=dynamite"])
    assert args.novelty == ["axe_to_break", "-axe_to_break", "dynamite"]
