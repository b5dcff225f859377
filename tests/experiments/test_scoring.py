"""Scoring learned operators against the world rules a novelty adds or changes: hand-made
operators against real novelties' rules, and the command on a real run's directory."""

from __future__ import annotations

import argparse

import pytest

from kb_agent.agent.spec import load_agent_spec
from kb_agent.commands.bench import score as bench
from kb_agent.errors import KBAgentError
from kb_agent.experiments.curriculum import from_novelties
from kb_agent.experiments.runner import RunConfig, run_curriculum
from kb_agent.experiments.literals import learned_literals, rule_truth
from kb_agent.experiments.scoring import env_action, not_revised, score, score_run, stage_operators
from kb_agent.kb import (
    Add, And, Atom, Compare, Delete, FluentRef, Not, Num, NumericEffect, Operator, OperatorMeta, Provenance,
)
from kb_agent.world import build_world
from tests.conftest import POGOSTICK


def rules_of(*novelties: str) -> dict:
    world = build_world("pogostick", list(novelties))
    return {rule.name: rule_truth(rule) for rule in world.rules}


def facing(x):
    return Atom("facing", (x,))


def count(fluent, x, op=">=", n=1):
    return Compare(op, FluentRef(fluent, (x,)), Num(n))


def change(fluent, x, n):
    return NumericEffect("increase" if n > 0 else "decrease", FluentRef(fluent, (x,)), Num(abs(n)))


def observed(name, action, precondition, effects):
    return learned_literals(Operator(name, precondition=And(tuple(precondition)), effects=tuple(effects),
                                     provenance=Provenance("observed", "axe_to_break"),
                                     meta=OperatorMeta(action=action)), action)


BREAK_TREE_PRE = [facing("tree"), count("world", "tree"), Atom("holding", ("axe",))]
BREAK_TREE_EFF = [Delete(facing("tree")), Add(facing("air")), change("world", "tree", -1), change("world", "air", 1),
                  change("inventory", "tree_log", 1)]


def test_a_rule_in_the_kb_terms():
    axe = rules_of("axe_to_break")["break_tree"]
    assert axe.preconditions == {"(facing tree)", "(holding axe)"}
    # what is faced stands on the map; the selected axe is held
    assert axe.implied == {"(>= (world tree) 1)", "(>= (inventory axe) 1)"}
    assert "(increase (inventory tree_log) 1)" in axe.effects and "(not (facing tree))" in axe.effects
    fire = rules_of("dynamite", "fire")
    assert "(<= (inventory water) 4)" in fire["collect_water_in_bowl"].preconditions
    assert {"(>= (inventory water) 5)", "(on_fire crafting_table)"} <= fire["extinguish_fire"].preconditions
    assert "(not (on_fire crafting_table))" in fire["extinguish_fire"].effects
    blast = fire["blast_ore"]  # changed by fire, on top of dynamite's rule
    assert {"(on_fire crafting_table)", "(increase (inventory iron) 4)"} <= blast.effects
    assert {"(holding air)", "(not (holding dynamite))"} <= blast.side_effects
    assert "(not (on_fire crafting_table))" in fire["craft_pogo_stick"].preconditions


def test_a_perfect_operator_scores_one():
    result = score("axe_to_break", [rules_of("axe_to_break")["break_tree"]],
                   [observed("op", "break", BREAK_TREE_PRE, BREAK_TREE_EFF)])
    assert [r.value for r in (result.pre_precision, result.pre_recall, result.eff_precision, result.eff_recall)] \
        == [1.0, 1.0, 1.0, 1.0]
    assert result.matched == {"break_tree": ("op",)} and result.unmatched_rules == ()


def test_a_spurious_precondition_lowers_precision_only():
    op = observed("op", "break", [*BREAK_TREE_PRE, Not(Atom("holding", ("plank",)))], BREAK_TREE_EFF)
    result = score("axe_to_break", [rules_of("axe_to_break")["break_tree"]], [op])
    assert (result.pre_precision.hits, result.pre_precision.total) == (3, 4)
    assert result.pre_recall.value == 1.0


def test_a_missing_effect_lowers_recall_only():
    op = observed("op", "break", BREAK_TREE_PRE, BREAK_TREE_EFF[:-1])
    result = score("axe_to_break", [rules_of("axe_to_break")["break_tree"]], [op])
    assert (result.eff_recall.hits, result.eff_recall.total) == (4, 5)
    assert result.eff_precision.value == 1.0


def test_an_unmatched_rule_gives_recall_zero():
    op = observed("op", "break", BREAK_TREE_PRE, BREAK_TREE_EFF)  # faces a tree, not the axe
    result = score("axe_to_break", [rules_of("axe_to_break")["collect_axe"]], [op])
    assert result.unmatched_rules == ("collect_axe",)
    assert result.pre_recall.value == 0.0 and result.eff_recall.value == 0.0
    assert result.pre_precision.value is None and "op (matches no rule of the novelty)" in result.unscored


def test_an_operator_lacking_what_another_of_its_rule_has_is_a_gap():
    rule = rules_of("axe_to_break")["break_tree"]
    weak = observed("weak", "break", BREAK_TREE_PRE[:2], BREAK_TREE_EFF)  # breaks a tree without the axe
    result = score("axe_to_break", [rule], [observed("op", "break", BREAK_TREE_PRE, BREAK_TREE_EFF), weak])
    assert result.pre_recall.value == 1.0  # taken together, (holding axe) is known
    assert result.gaps == (("weak", "preconditions", "(holding axe)"),)


def test_an_operator_that_tests_no_facing_is_scored_against_every_rule_of_its_action():
    rules = rules_of("axe_to_break")
    careless = observed("op", "break", [count("world", "tree")], BREAK_TREE_EFF)
    result = score("axe_to_break", [rules["collect_axe"], rules["break_tree"]], [careless])
    assert result.matched == {"collect_axe": ("op",), "break_tree": ("op",)} and result.unmatched_rules == ()
    assert result.pre_recall.value == 0.0  # neither (facing tree) nor (facing axe), nor (holding axe)
    assert result.pre_precision.value == result.eff_precision.value == 1.0  # true of break_tree


def test_strict_comparisons_and_negative_amounts_are_normalized():
    rule = rules_of("dynamite", "fire")["collect_water"]
    op = observed("op", "collect_water", [facing("water_tap"), count("world", "water_tap"),
                                          count("inventory", "water", "<", 1)],
                  [NumericEffect("decrease", FluentRef("inventory", ("water",)), Num(-1))])
    result = score("fire", [rule], [op])
    assert result.pre_recall.value == result.eff_recall.value == 1.0


def test_a_learned_operator_is_scored_by_the_action_of_what_it_supersedes(pogostick_kb):
    learned = Operator("learned_break_1", provenance="learned:axe_to_break", meta=OperatorMeta(supersedes="break"))
    executors = {"break": ["break"], "approach": ["approach {to}"]}
    assert env_action(learned, pogostick_kb, executors) == "break"
    assert env_action(Operator("learned_x", provenance="learned:x"), pogostick_kb, executors) is None


def test_a_stage_scores_what_it_learned_and_what_it_revised(pogostick_kb):
    earlier = Operator("observed_craft_1", precondition=facing("crafting_table"), provenance="observed:dynamite",
                       meta=OperatorMeta(action="craft_pogo_stick"))
    kept = Operator("observed_break_1", precondition=facing("tree"), provenance="observed:axe_to_break",
                    meta=OperatorMeta(action="break"))
    before = pogostick_kb.snapshot()
    before.add_operator(earlier)
    before.add_operator(kept)
    after = before.snapshot()
    after.replace_operator(earlier.name, Operator(
        earlier.name, precondition=And((facing("crafting_table"), count("inventory", "rubber"))),
        provenance=earlier.provenance, meta=earlier.meta))
    after.add_operator(Operator("observed_extinguish_1", provenance="observed:fire", meta=OperatorMeta(action="x")))
    chosen, revised = stage_operators(after, before, "fire")
    assert [op.name for op in chosen] == ["observed_craft_1", "observed_extinguish_1"]
    assert revised == ["observed_craft_1"]


def test_an_earlier_model_of_a_changed_rule_is_named(pogostick_kb):
    changed = [rules_of("dynamite")["craft_pogo_stick"]]  # now needs iron
    notes = not_revised(pogostick_kb, pogostick_kb.enabled_operators(), changed, load_agent_spec(POGOSTICK))
    assert notes == ["craft_pogo_stick (an earlier model of craft_pogo_stick, not revised)"]


def test_a_folder_that_is_not_a_run_is_refused(tmp_path):
    with pytest.raises(KBAgentError, match="not a run directory"):
        score_run(tmp_path)


def test_the_command_scores_a_real_run(tmp_path, capsys):
    curriculum = from_novelties(POGOSTICK, ["axe_to_break"], with_initial=False)
    run_curriculum(curriculum, RunConfig(eval_episodes=2), tmp_path)
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    assert bench.run(parser.parse_args([str(tmp_path)])) == 0
    out = capsys.readouterr().out
    assert "axe_to_break" in out and "collect_axe" in out
    [stage] = score_run(tmp_path)
    assert stage.stage == "axe_to_break" and stage.pre_recall.value > 0 and stage.eff_recall.value > 0
