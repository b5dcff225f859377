# A non-blocking effect change: extract_rubber gives 2 rubber instead of 1.
name: extra_rubber
description: Extracting rubber yields 2 rubber.
world: pogostick
rules:
  change:
    extract_rubber:
      do: {inventory: {rubber: 2}}
ground_truth:
  changed_rules: [extract_rubber]
  expected_failure: null
  failure_kind: unexpected_effect
  # extract_rubber with its true effect
  learned_operator:
    preconditions: ["(holding tree_tap)", "(facing tree)"]
    effects: ["(increase (inventory rubber) 2)"]
  notes: >-
    The plan still reaches the goal; after extract_rubber the inventory holds one rubber
    more than the domain predicts (an unexpected, beneficial effect), left over at the end.
