# A new ingredient from a new source, at the end of a chain of new intermediate items: the
# pogo stick also needs 1 spring. Copper veins lie in the world; `break` facing one gives 1
# copper (the vein is gone); the new action `draw_wire` at the crafting table turns 1 copper
# into 1 wire; the new action `coil`, at the table with the wire selected, 2 sticks and a
# plank carried, turns the wire and 2 sticks into a spring (the plank, the former, stays).
# Six steps from the table back to the table. The pogostick plan fails at `craft_pogo_stick`.
name: coiled_spring
description: The pogo stick also needs a spring, coiled at the table from wire drawn from copper.
world: pogostick
entities:
  copper_vein: {count: 2, glyph: "c", color: [184, 115, 51]}
items: [copper, wire, spring]
actions: [draw_wire, coil]
rules:
  add:
    - name: mine_copper                                 # break facing a vein takes its copper
      action: break
      when: {facing: copper_vein}
      do: {faced: air, inventory: {copper: 1}}
    - name: draw_wire                                   # copper drawn into wire at the table
      action: draw_wire
      when: {facing: crafting_table}
      do: {inventory: {copper: -1, wire: 1}}
    - name: coil_spring                                 # wire in hand, sticks and a plank carried
      action: coil
      when: {facing: crafting_table, selected: wire, at_least: {plank: 1}}
      do: {inventory: {wire: -1, stick: -2, spring: 1}}
  change:
    craft_pogo_stick:                                   # and the spring
      do: {inventory: {stick: -4, plank: -2, rubber: -1, spring: -1, pogo_stick: 1}}
ground_truth:
  new_entities: [copper_vein]
  new_items: [copper, wire, spring]
  new_actions: [draw_wire, coil]
  added_rules: [mine_copper, draw_wire, coil_spring]
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach copper_vein, break, approach crafting_table, draw_wire, select wire, coil,
             craft_pogo_stick]
  # the solution as one operator standing in for craft_pogo_stick (as dynamite's)
  learned_operator:
    preconditions: ["(facing crafting_table)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 4)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
    # the coil's 2 sticks, one vein gone, the wire used up so nothing is held
    side_effects: ["(decrease (inventory stick) 2)", "(decrease (world copper_vein) 1)",
                   "(increase (world air) 1)", "(holding air)", "(not (holding tree_tap))",
                   "(not (holding tree_log))", "(not (holding plank))", "(not (holding stick))",
                   "(not (holding rubber))"]
  notes: >-
    craft_pogo_stick needs a spring ("no rule applies" without one). The copper veins are
    new in the world counts; draw_wire and coil work only facing the crafting table, coil
    only with the wire selected (not the tree tap the plan holds), at least 2 sticks and 1
    plank in the inventory. The plan brings 7 sticks and 4 planks: the coil leaves 5 and 4,
    enough for the pogo stick.
