# An effect change of a known action, a smaller yield: craft_plank turns 1 log into 2 planks,
# not 4. The plan's 3 logs give 6 planks, its 2 craft_stick take 4, and craft_tree_tap finds 2
# of the 4 planks it needs: the pogostick plan fails at `craft_tree_tap` (the monitor sees the
# missing effect already at the first `craft_plank`).
name: half_planks
description: Crafting planks yields 2 planks per log instead of 4.
world: pogostick
rules:
  change:
    craft_plank:
      do: {inventory: {tree_log: -1, plank: 2}}
ground_truth:
  changed_rules: [craft_plank]
  expected_failure: craft_tree_tap
  failure_kind: missing_effect
  solution: [approach tree, break, craft_plank, approach crafting_table, craft_tree_tap]
  # craft_plank with its true effect
  learned_operator:
    preconditions: ["(>= (inventory tree_log) 1)"]
    effects: ["(decrease (inventory tree_log) 1)", "(increase (inventory plank) 2)"]
  notes: >-
    Every craft_plank gives 2 planks where the domain says 4 (missing_effect at the first
    one); the plan then runs short at craft_tree_tap. The task needs 10 planks (tap 4, two
    craft_stick 4, pogo stick 2), i.e. all 5 trees, so rubber must be extracted before the
    last tree is felled. After the solution (4 trees felled) the rest of the plan runs short
    again at craft_pogo_stick (0 of 2 planks): extracting first, then felling the last tree
    and crafting its 2 planks, recovers it.
