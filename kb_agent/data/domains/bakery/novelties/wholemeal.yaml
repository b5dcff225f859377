# A renamed item: grinding gives wholemeal, no flour, and kneading takes 2 wholemeal where it
# took flour; nothing makes or takes flour any more. Every step of the bakery plan still has
# its effect and the plan reaches the goal, but the monitor sees flour missing at the first
# `grind`.
name: wholemeal
description: Grinding yields wholemeal instead of flour, and kneading takes wholemeal.
world: bakery
items: [wholemeal]
rules:
  change:
    grind_grain:                # what gave flour gives wholemeal ...
      do: {inventory: {grain: -2, wholemeal: 1}}
    knead_dough:                # ... and what took flour takes wholemeal
      do: {inventory: {wholemeal: -2, water: -1, dough: 1}}
ground_truth:
  new_items: [wholemeal]
  changed_rules: [grind_grain, knead_dough]
  expected_failure: null
  failure_kind: missing_effect
  # grind with its true effects
  learned_operator:
    preconditions: ["(facing mill)", "(>= (inventory grain) 2)"]
    effects: ["(decrease (inventory grain) 2)", "(increase (inventory wholemeal) 1)"]
  notes: >-
    grind takes 2 grain and gives wholemeal, an item new to the KB (missing effect: no
    flour); knead, which the KB thinks needs flour, works with 2 wholemeal and 1 water. A
    model that keeps flour predicts knead to fail where it works.
