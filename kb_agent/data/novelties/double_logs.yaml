# An effect change with no failure: breaking a tree yields 2 logs instead of 1.
name: double_logs
description: Breaking a tree yields 2 tree logs.
world: pogostick
rules:
  change:
    break_tree:
      do: {inventory: {tree_log: 2}}
ground_truth:
  changed_rules: [break_tree]
  expected_failure: null
  failure_kind: unexpected_effect
  notes: >-
    The plan still reaches the goal; after each break the inventory holds one log more
    than the domain predicts (an unexpected, beneficial effect of break).
