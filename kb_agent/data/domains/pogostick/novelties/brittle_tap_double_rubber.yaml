# Two changes at once, an effect change and a higher requirement: the tree tap breaks after
# one use (extract_rubber uses it up, and so leaves nothing selected), and the pogo stick
# takes 2 rubber, not 1. The plan taps once: the monitor sees the tap gone at
# `extract_rubber`, and the pogostick plan fails at `craft_pogo_stick` (1 of 2 rubber).
name: brittle_tap_double_rubber
description: The tree tap breaks after one use, and the pogo stick takes 2 rubber.
world: pogostick
rules:
  change:
    extract_rubber:                                     # one rubber per tap: the tap is used up
      do: {inventory: {rubber: 1, tree_tap: -1}}
    craft_pogo_stick:                                   # 2 rubber instead of 1
      do: {inventory: {stick: -4, plank: -2, rubber: -2, pogo_stick: 1}}
ground_truth:
  changed_rules: [extract_rubber, craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: unexpected_effect
  solution: [craft_tree_tap, select tree_tap, approach tree, extract_rubber, break, craft_plank,
             approach crafting_table, craft_pogo_stick]
  notes: >-
    After extract_rubber the tree tap is gone and nothing is selected (an unexpected
    effect); at the table with 1 rubber, 7 sticks and 4 planks craft_pogo_stick does
    nothing ("no rule applies"). A second tap takes the 4 planks, so the pogo stick's 2
    planks must come from another log: the solution taps one of the 2 trees left, then
    fells it. Tapping needs a standing tree, so the second rubber must be extracted before
    the trees run out.
