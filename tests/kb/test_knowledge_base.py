"""The KnowledgeBase: growing it, checking changes, snapshots, diff, and its semantics."""

from __future__ import annotations

import subprocess
import sys

import pytest

from kb_agent.kb import (
    INITIAL, Add, And, Atom, Compare, Delete, Entity, FluentRef, ForallEffect, KBError, Not, Num,
    NumericEffect, Operator, Provenance, SlotsFull, State, When, holds,
)
from kb_agent.kb.state import apply


def test_importing_kb_loads_nothing_heavy():
    code = ("import sys, kb_agent.kb, kb_agent.pddl; "
            "heavy = [m for m in sys.modules if m.split('.')[0] in ('unified_planning', 'torch', 'gymnasium')]; "
            "print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_add_entity_and_operator_record_provenance(pogostick_kb):
    kb = pogostick_kb
    kb.add_entity(Entity("axe", "physobj", constant=True, provenance="novelty:axe_to_break"))
    op = Operator("collect_axe", (), And((Atom("facing", ("axe",)),)),
                  (NumericEffect("increase", FluentRef("inventory", ("axe",)), Num(1)),), provenance="learned:1")
    kb.add_operator(op)
    assert kb.entities["axe"].provenance == Provenance("novelty", "axe_to_break")
    assert kb.operators["collect_axe"].provenance == Provenance("learned", "1")
    assert kb.operators["break"].provenance == INITIAL
    assert [c.name for c in kb.history[-2:]] == ["axe", "collect_axe"]


@pytest.mark.parametrize("op, message", [
    (Operator("bad", (), Atom("flying", ())), "unknown predicate 'flying'"),
    (Operator("bad", (), Atom("facing", ("a", "b"))), "takes 1 arguments, got 2"),
    (Operator("bad", (), Atom("facing", ("?x",))), r"variable \?x is not a parameter"),
    (Operator("bad", (), Atom("facing", ("unicorn",))), "unknown entity 'unicorn'"),
    (Operator("bad", (("?x", "mineral"),)), "unknown type 'mineral'"),
    (Operator("break"), "already exists"),
])
def test_inconsistent_operators_are_refused(pogostick_kb, op, message):
    with pytest.raises(KBError, match=message):
        pogostick_kb.add_operator(op)


def test_replace_and_disable_operator_keep_order_and_history(pogostick_kb):
    kb = pogostick_kb
    order = list(kb.operators)
    new = Operator("break_with_axe", provenance="learned:2")
    kb.replace_operator("break", new)
    assert list(kb.operators)[order.index("break")] == "break_with_axe"
    kb.disable_operator("craft_plank", provenance="learned:3")
    assert not kb.operators["craft_plank"].enabled
    assert "craft_plank" not in [op.name for op in kb.enabled_operators()]
    assert [c.action for c in kb.history[-2:]] == ["replaced", "disabled"]


def test_placeholder_slots_fill_in_order_and_run_out(pogostick_kb):
    kb = pogostick_kb
    kb.slots.capacity["entity"] = 2
    assert kb.fill_placeholder("entity", "axe", "novelty:a").index == 0
    assert kb.fill_placeholder("entity", "axe", "novelty:a").index == 0  # idempotent
    assert kb.fill_placeholder("entity", "iron", "novelty:b").index == 1
    with pytest.raises(SlotsFull, match="all 2 entity placeholder slots are taken"):
        kb.fill_placeholder("entity", "water", "novelty:c")


def test_snapshot_is_independent_and_diff_reports_changes(pogostick_kb):
    before = pogostick_kb.snapshot()
    assert before == pogostick_kb
    pogostick_kb.add_entity(Entity("axe", "physobj", constant=True, provenance="novelty:x"))
    pogostick_kb.disable_operator("break", "novelty:x")
    pogostick_kb.slots.capacity["action"] = 1
    pogostick_kb.fill_placeholder("action", "blast", "novelty:x")
    assert before != pogostick_kb
    assert "axe" not in before.entities and before.operators["break"].enabled
    delta = before.diff(pogostick_kb)
    assert delta.added == {"entities": ["axe"]}
    assert delta.changed == {"operators": ["break"]}
    assert delta.slots_filled == ["action[0]=blast"]
    assert "+ entities: axe" in str(delta) and "~ operators: break" in str(delta)
    assert not before.diff(before.snapshot())
    assert str(before.diff(before.snapshot())) == "no change"


def test_plan_semantics_on_pogostick(pogostick_kb):
    kb = pogostick_kb
    s0 = kb.task.init
    assert kb.applicable("approach", ("air", "tree"), s0)
    assert not kb.applicable("break", (), s0)
    s1 = kb.apply("approach", ("air", "tree"), s0)
    s2 = kb.apply("break", (), s1)
    assert s2.value(FluentRef("inventory", ("tree_log",))) == 1
    assert s2.value(FluentRef("world", ("tree",))) == 4
    assert Atom("facing", ("air",)) in s2.atoms and Atom("facing", ("tree",)) not in s2.atoms
    _, failed = kb.simulate([("approach", ("air", "tree")), ("craft_stick", ())])
    assert failed == 1


def test_conditional_and_universal_effects_and_undefined_fluents():
    universe = {"object": ("a", "b")}
    state = State(frozenset({Atom("p", ("a",))}), {FluentRef("n"): 1})
    effects = (ForallEffect((("?x", "object"),), (When(Atom("p", ("?x",)), (Add(Atom("q", ("?x",))),)),)),
               Delete(Atom("p", ("a",))), Add(Atom("p", ("a",))),  # add wins over delete
               NumericEffect("increase", FluentRef("n"), Num(2)),
               NumericEffect("increase", FluentRef("undefined"), Num(2)))
    after = apply(effects, state, universe)
    assert after.atoms == {Atom("p", ("a",)), Atom("q", ("a",))}
    assert after.value(FluentRef("n")) == 3 and isinstance(after.value(FluentRef("n")), int)
    assert after.value(FluentRef("undefined")) is None
    assert not holds(Compare(">=", FluentRef("undefined"), Num(0)), after)
    assert holds(Not(Atom("q", ("b",))), after)
