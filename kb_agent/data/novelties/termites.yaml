# Felling a tree lets termites out: every break of a tree (re)infests the crafting table, and
# nothing can be crafted at an infested table. A vinegar barrel gives 1 unit of vinegar per
# `draw_vinegar`; the agent carries only 1 unless it holds a jug (lying in the world, `break`
# collects it), then up to 3. `spray` facing the infested table takes 3 units at once.
# Stands alone (the trigger is the base `break`). The pogostick plan fails at
# `craft_tree_tap`, its first craft at the table after three breaks.
name: termites
description: Breaking a tree infests the crafting table with termites; spray them with 3 units of vinegar.
world: pogostick
entities:
  vinegar_barrel: {count: 1, glyph: "v", color: [150, 60, 90]}
  jug: {count: 1, glyph: "j", color: [205, 170, 135]}
items: [vinegar, jug]
actions: [draw_vinegar, spray]
states: [infested]
rules:
  add:
    - name: collect_jug
      action: break
      when: {facing: jug}
      do: {faced: air, inventory: {jug: 1}}
    - name: draw_vinegar_in_jug
      action: draw_vinegar
      when: {facing: vinegar_barrel, at_least: {jug: 1}, less_than: {vinegar: 3}}
      do: {inventory: {vinegar: 1}}
    - name: draw_vinegar
      action: draw_vinegar
      when: {facing: vinegar_barrel, less_than: {vinegar: 1}}
      do: {inventory: {vinegar: 1}}
    - name: spray_termites
      action: spray
      when: {facing: crafting_table, faced_has: [infested]}
      do: {inventory: {vinegar: -3}, remove_faced_states: [infested]}
  change:
    break_tree:
      do: {add_states: {crafting_table: [infested]}}
    craft_tree_tap:
      when: {faced_lacks: [infested]}
    craft_pogo_stick:
      when: {faced_lacks: [infested]}
ground_truth:
  new_entities: [vinegar_barrel, jug]
  new_items: [vinegar, jug]
  new_actions: [draw_vinegar, spray]
  new_states: [infested]
  added_rules: [collect_jug, draw_vinegar_in_jug, draw_vinegar, spray_termites]
  changed_rules: [break_tree, craft_tree_tap, craft_pogo_stick]
  expected_failure: craft_tree_tap
  failure_kind: precondition
  solution: [approach jug, break, approach vinegar_barrel, draw_vinegar, draw_vinegar,
             draw_vinegar, approach crafting_table, spray, craft_tree_tap]
  notes: >-
    After the first break of a tree the table is infested (info states), so craft_tree_tap
    and craft_pogo_stick do nothing there. Without the jug only 1 unit of vinegar can be
    carried, never the 3 spray needs. The plan breaks no tree after crafting the tap, so once
    sprayed the table stays clean and craft_pogo_stick works; a plan that breaks a tree later
    (ENHSP's) infests it again.
