# A higher numeric requirement on a second recipe: the tree tap takes 8 planks and 2 sticks,
# not 4 and 1. A plan that crafts it with 4 planks and 1 stick at hand (ENHSP's, for the
# domain as written) fails at `craft_tree_tap` with the KB's precondition true, and nothing
# new is there to face or hold. The hand-written pogostick plan has 8 planks at hand there:
# the tap takes them all, and the plan fails at `craft_pogo_stick` for lack of planks.
name: heavy_tap
description: Crafting the tree tap takes 8 planks and 2 sticks instead of 4 and 1.
world: pogostick
rules:
  change:
    craft_tree_tap:
      do: {inventory: {plank: -8, stick: -2, tree_tap: 1}}
ground_truth:
  changed_rules: [craft_tree_tap]
  expected_failure: craft_pogo_stick
  failure_kind: unexpected_effect
  solution: [approach tree, break, craft_plank, approach crafting_table, craft_pogo_stick]
  # craft_tree_tap with its true requirement and effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory plank) 8)", "(>= (inventory stick) 2)"]
    effects: ["(decrease (inventory plank) 8)", "(decrease (inventory stick) 2)",
              "(increase (inventory tree_tap) 1)"]
  notes: >-
    With 4 planks and 1 stick craft_tree_tap does nothing ("no rule applies"); one more log
    (4 planks) gives the 8, and the sticks the plan makes for the pogo stick cover the 2.
    In the hand-written plan the monitor sees the tap take 4 planks and 1 stick more than
    expected (an unexpected effect that does not block it).
