# A higher numeric requirement: the pogo stick takes 8 sticks, not 4 (planks and rubber as
# before). The plan comes to the table with 7 sticks (8 crafted, 1 in the tree tap): the
# pogostick plan fails at `craft_pogo_stick`.
name: heavy_pogo
description: Crafting the pogo stick takes 8 sticks instead of 4.
world: pogostick
rules:
  change:
    craft_pogo_stick:
      do: {inventory: {stick: -8, plank: -2, rubber: -1, pogo_stick: 1}}
ground_truth:
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [craft_stick, craft_pogo_stick]
  # craft_pogo_stick with its true requirement and effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory stick) 8)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 8)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
  notes: >-
    With 7 sticks, 4 planks and 1 rubber craft_pogo_stick does nothing ("no rule applies");
    one more craft_stick (2 of the 4 planks, +4 sticks) leaves 11 sticks and the 2 planks
    the pogo stick still needs.
