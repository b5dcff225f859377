# A higher numeric requirement of 1.25x: the pogo stick takes 5 sticks, not 4 (planks and
# rubber as before). The trading plan crafts sticks once (4) and comes to the table with
# exactly 4: it fails at `craft_pogo_stick`.
name: five_stick_pogo
description: Crafting the pogo stick takes 5 sticks instead of 4.
world: trading
rules:
  change:
    craft_pogo_stick:                                   # one stick more, the rest unchanged
      do: {inventory: {stick: -5, plank: -2, rubber: -1, pogo_stick: 1}}
ground_truth:
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach tree, break, craft_plank, craft_stick, approach crafting_table, craft_pogo_stick]
  # craft_pogo_stick with its true requirement and effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory stick) 5)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 5)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
  notes: >-
    With 4 sticks, 2 planks and 1 rubber craft_pogo_stick does nothing ("no rule
    applies"). A second craft_stick would take the 2 planks the pogo stick needs, so one
    more log comes first (2 of the 4 trees are left): 6 planks, then 4 planks and 8 sticks.
