# A new precondition needing a new item that lies nowhere on the map: a loaf goes into the
# oven only on a peel, selected. The peel is made, three new actions away: `chop` fells a
# birch for a log, `saw` cuts the log into 2 boards, `carve` shapes 2 boards into a peel
# (saw and carve work anywhere). The peel is a tool: baking keeps it. The bakery plan fails
# at `bake`.
name: baker_peel
description: Baking needs a peel selected; the peel is carved from boards sawn from a birch log.
world: bakery
entities:
  birch: {count: 2, glyph: "b", color: [225, 225, 200]}
items: [log, board, peel]
actions: [chop, saw, carve]
rules:
  add:
    - name: chop_birch          # the birch is felled
      action: chop
      when: {facing: birch}
      do: {faced: air, inventory: {log: 1}}
    - name: saw_log
      action: saw
      do: {inventory: {log: -1, board: 2}}
    - name: carve_peel
      action: carve
      do: {inventory: {board: -2, peel: 1}}
  change:
    bake_bread:                 # the peel must be held, and is not used up
      when: {selected: peel}
ground_truth:
  new_entities: [birch]
  new_items: [log, board, peel]
  new_actions: [chop, saw, carve]
  added_rules: [chop_birch, saw_log, carve_peel]
  changed_rules: [bake_bread]
  expected_failure: bake
  failure_kind: precondition
  solution: [approach birch, chop, saw, carve, select peel, approach oven, bake]
  notes: >-
    bake facing the oven with 1 dough does nothing ("no rule applies"), and nothing on the
    map is a peel: it must be made from a birch (chop, saw, carve) and selected. The peel
    stays in the inventory and selected after baking.
