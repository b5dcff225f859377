# A new ingredient from a new source through a new action: the pogo stick is also glued with
# 1 resin. Amber rocks lie in the world; `chip` facing one gives 1 resin (the rock stays).
# The pogostick plan fails at `craft_pogo_stick` (no resin).
name: resin_glue
description: The pogo stick also needs 1 resin, chipped from an amber rock with the new action chip.
world: pogostick
entities:
  amber_rock: {count: 2, glyph: "A", color: [255, 176, 0]}
items: [resin]
actions: [chip]
rules:
  add:
    - name: chip_amber
      action: chip
      when: {facing: amber_rock}
      do: {inventory: {resin: 1}}
  change:
    craft_pogo_stick:
      do: {inventory: {stick: -4, plank: -2, rubber: -1, resin: -1, pogo_stick: 1}}
ground_truth:
  new_entities: [amber_rock]
  new_items: [resin]
  new_actions: [chip]
  added_rules: [chip_amber]
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach amber_rock, chip, approach crafting_table, craft_pogo_stick]
  # the solution as one operator standing in for craft_pogo_stick (as dynamite's); the one
  # resin chipped is the one used, and the rock stays, so nothing else is left changed
  learned_operator:
    preconditions: ["(facing crafting_table)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 4)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
  notes: >-
    craft_pogo_stick needs 1 resin; resin comes only from chipping an amber rock (any
    number of times: the rock is not used up).
