# A higher numeric requirement of 3x on a recipe of two counts: the tree tap takes 12 planks
# and 3 sticks, not 4 and 1. The plan has 8 planks when it comes to the table for the tap:
# the pogostick plan fails at `craft_tree_tap`, with the KB's precondition (4 planks) true.
name: tap_of_twelve
description: Crafting the tree tap takes 12 planks and 3 sticks instead of 4 and 1.
world: pogostick
rules:
  change:
    craft_tree_tap:                                     # 3x both ingredients
      do: {inventory: {plank: -12, stick: -3, tree_tap: 1}}
ground_truth:
  changed_rules: [craft_tree_tap]
  expected_failure: craft_tree_tap
  failure_kind: precondition
  solution: [approach tree, break, craft_plank, approach crafting_table, craft_tree_tap]
  # craft_tree_tap with its true requirement and effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory plank) 12)", "(>= (inventory stick) 3)"]
    effects: ["(decrease (inventory plank) 12)", "(decrease (inventory stick) 3)",
              "(increase (inventory tree_tap) 1)"]
  notes: >-
    With 8 planks and 8 sticks craft_tree_tap does nothing ("no rule applies"). A fourth
    log (4 planks) gives the 12; the tap then leaves 0 planks and 5 sticks, so the pogo
    stick's 2 planks must come from the fifth and last tree, felled after it is tapped for
    the rubber (felled first, no tree is left to tap). The task needs all 5 trees.
