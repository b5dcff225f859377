# A new precondition over symbols the KB already has (an item selected): the pogo stick is
# crafted only with a plank selected. The plan comes to the table with the tree tap
# selected: the pogostick plan fails at `craft_pogo_stick`.
name: plank_in_hand
description: Crafting the pogo stick needs a plank selected.
world: pogostick
rules:
  change:
    craft_pogo_stick:                                   # the table in front, and a plank in hand
      when: {selected: plank}
ground_truth:
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [select plank, craft_pogo_stick]
  # the solution as one operator standing in for craft_pogo_stick
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory stick) 4)", "(>= (inventory plank) 2)",
                    "(>= (inventory rubber) 1)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 4)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
    # selecting the plank deselects the tree tap; where the last planks are used, nothing is held
    side_effects: ["(holding plank)", "(not (holding tree_tap))", "(not (holding air))",
                   "(holding air)", "(not (holding plank))", "(not (holding tree_log))",
                   "(not (holding stick))", "(not (holding rubber))"]
  notes: >-
    At the table with 4 planks, 7 sticks and 1 rubber, craft_pogo_stick does nothing with
    the tree tap selected ("no rule applies"); with a plank selected it works (2 of the 4
    planks used, the rest still selected).
