# An effect change of a known action, a tool consumed by use: extract_rubber uses up the
# tree tap (and so leaves nothing selected). The pogostick plan extracts once, so it still
# reaches the goal, with an unexpected effect; a plan that extracts twice (ENHSP's in
# tests/world/test_plans.py) fails at its second `extract_rubber`: a second use needs a new tap.
name: worn_tap
description: The tree tap wears out; each rubber extraction uses one tap up.
world: pogostick
rules:
  change:
    extract_rubber:
      do: {inventory: {rubber: 1, tree_tap: -1}}
ground_truth:
  changed_rules: [extract_rubber]
  expected_failure: null
  failure_kind: unexpected_effect
  # extract_rubber with its true effects
  learned_operator:
    preconditions: ["(holding tree_tap)", "(facing tree)"]
    effects: ["(increase (inventory rubber) 1)", "(decrease (inventory tree_tap) 1)"]
    # the last tap gone, nothing is selected
    side_effects: ["(holding air)", "(not (holding tree_tap))"]
  notes: >-
    The plan still reaches the goal; after extract_rubber the tree tap is gone and nothing
    is selected (an unexpected effect). Each further rubber needs a new tap (craft_tree_tap
    at the table: 4 planks, 1 stick) selected again.
