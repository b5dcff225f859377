"""Load a domain, add an operator to its KnowledgeBase, write it out and plan with it."""

from dataclasses import replace

from kb_agent.kb import And, Atom, Compare, Entity, FluentRef, Num, NumericEffect, Operator
from kb_agent.pddl import read_dir, write
from kb_agent.planning import Planner

kb = read_dir("domains/pogostick")
chest, sticks = FluentRef("inventory", ("chest",)), FluentRef("inventory", ("stick",))
kb.add_entity(Entity("chest", "physobj", constant=True, provenance="example"))
kb.add_operator(Operator(  # a shortcut: a chest of sticks beside the crafting table
    "open_chest",
    precondition=And((Atom("facing", ("crafting_table",)), Compare("=", chest, Num(0)))),
    effects=(NumericEffect("increase", sticks, Num(8)), NumericEffect("increase", chest, Num(1))),
    provenance="example"))
kb.set_task(replace(kb.task, init=kb.task.init.with_changes(values={chest: 0})))

domain_file, problem_file = write(kb, "/tmp/kb-agent-example")
result = Planner(timeout=10).solve(kb)
print(f"wrote {domain_file}; {result.status.value}: {len(result.plan)} steps")
for step in result.plan:
    print("  ", step)
