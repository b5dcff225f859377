# A higher numeric requirement, 3x: a loaf takes 3 dough, not 1. The bakery plan kneads 1
# dough and fails at `bake`, the KB's precondition true. 3 dough take 6 flour (all 12 grain
# of the 6 wheat) and 3 water; the bucket holds 2, so the water is drawn in two trips.
name: big_loaf
description: Baking a loaf takes 3 dough instead of 1.
world: bakery
rules:
  change:
    bake_bread:
      do: {inventory: {dough: -3, bread: 1}}
ground_truth:
  changed_rules: [bake_bread]
  expected_failure: bake
  failure_kind: precondition
  solution: [approach well, draw_water, draw_water,
             approach wheat, harvest, approach mill, grind,
             approach wheat, harvest, approach mill, grind,
             approach wheat, harvest, approach mill, grind,
             approach wheat, harvest, approach mill, grind,
             knead, knead, approach oven, bake]
  # bake with its true requirement and effects
  learned_operator:
    preconditions: ["(facing oven)", "(>= (inventory dough) 3)"]
    effects: ["(decrease (inventory dough) 3)", "(increase (inventory bread) 1)"]
  notes: >-
    With 1 dough bake does nothing ("no rule applies"). The plan has used 2 of the 6 wheat;
    the other 4 give the 4 flour of two more dough, so no wheat may be wasted: the task
    needs every one. Water: 2 more units, one bucketful.
