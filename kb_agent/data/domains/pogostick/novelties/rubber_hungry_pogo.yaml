# A higher numeric requirement of 3x on a count of 1: the pogo stick takes 3 rubber, not 1
# (sticks and planks as before). The plan taps one rubber and comes to the table with it:
# the pogostick plan fails at `craft_pogo_stick`.
name: rubber_hungry_pogo
description: Crafting the pogo stick takes 3 rubber instead of 1.
world: pogostick
rules:
  change:
    craft_pogo_stick:                                   # 3x the rubber, the rest unchanged
      do: {inventory: {stick: -4, plank: -2, rubber: -3, pogo_stick: 1}}
ground_truth:
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach tree, extract_rubber, extract_rubber, approach crafting_table, craft_pogo_stick]
  # craft_pogo_stick with its true requirement and effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory rubber) 3)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 4)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 3)"]
  notes: >-
    With 1 rubber, 7 sticks and 4 planks craft_pogo_stick does nothing ("no rule applies").
    The tree tap is not used up and stays selected, so two more extractions from either of
    the 2 trees the plan leaves standing give the 3.
