# A known action yielding a new item that a new action converts into the old one: grinding
# gives 1 bran flour, not flour; the new action `sift` turns 1 bran flour into 1 flour
# (anywhere). The bakery plan fails at `knead` (no flour); the monitor sees the missing flour
# already at the first `grind`.
name: bran_flour
description: Grinding yields bran flour; the new action sift turns 1 bran flour into 1 flour.
world: bakery
items: [bran_flour]
actions: [sift]
rules:
  add:
    - name: sift_flour
      action: sift
      do: {inventory: {bran_flour: -1, flour: 1}}
  change:
    grind_grain:
      do: {inventory: {grain: -2, bran_flour: 1}}
ground_truth:
  new_items: [bran_flour]
  new_actions: [sift]
  added_rules: [sift_flour]
  changed_rules: [grind_grain]
  expected_failure: knead
  failure_kind: missing_effect
  solution: [sift, sift, knead]
  # grind with its true effects
  learned_operator:
    preconditions: ["(facing mill)", "(>= (inventory grain) 2)"]
    effects: ["(decrease (inventory grain) 2)", "(increase (inventory bran_flour) 1)"]
  notes: >-
    grind still takes 2 grain but gives bran flour, an item new to the KB (missing effect:
    no flour); knead then has no flour ("no rule applies"). Each bran flour needs one sift.
