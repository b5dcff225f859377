# A role moved to a new entity while the old one is gone: the crafting table is gone (a new
# map holds none); a workbench stands in its place, and craft_tree_tap and craft_pogo_stick
# work only facing it. With no crafting table no plan exists from the start; carried out
# anyway, the pogostick plan fails at `approach` (approach crafting_table: none on the map).
name: new_workbench
description: No crafting table; a workbench is where the tree tap and the pogo stick are crafted.
world: pogostick
entities:
  workbench: {count: 1, glyph: "W", color: [120, 80, 40]}
counts: {crafting_table: 0}
rules:
  change:
    craft_tree_tap:
      when: {facing: workbench}
    craft_pogo_stick:
      when: {facing: workbench}
ground_truth:
  new_entities: [workbench]
  changed_rules: [craft_tree_tap, craft_pogo_stick]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach workbench, craft_tree_tap]
  notes: >-
    info["world"] shows 0 crafting tables and 1 workbench. The plan gets its logs, planks
    and sticks as before, then cannot approach a crafting table; facing the workbench,
    craft_tree_tap and later craft_pogo_stick work as they did at the table.
