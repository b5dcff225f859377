# A known action yielding a new item that a new action converts into the old one:
# extract_rubber gives 1 latex, not rubber; the new action `cure` turns 1 latex into 1
# rubber. The pogostick plan fails at `craft_pogo_stick` (no rubber); the monitor sees
# extract_rubber change nothing it can name already.
name: raw_latex
description: Extracting rubber yields latex; the new action cure turns 1 latex into 1 rubber.
world: pogostick
items: [latex]
actions: [cure]
rules:
  add:
    - name: cure_latex
      action: cure
      do: {inventory: {latex: -1, rubber: 1}}
  change:
    extract_rubber:
      do: {inventory: {latex: 1}}
ground_truth:
  new_items: [latex]
  new_actions: [cure]
  added_rules: [cure_latex]
  changed_rules: [extract_rubber]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [cure, craft_pogo_stick]
  # extract_rubber with its true effect
  learned_operator:
    preconditions: ["(holding tree_tap)", "(facing tree)"]
    effects: ["(increase (inventory latex) 1)"]
  notes: >-
    extract_rubber has an effect in the world (latex, an item new to the KB) but none the
    KB can name, so the monitor reports it as refused (precondition); craft_pogo_stick then
    lacks the rubber ("no rule applies"). cure works anywhere.
