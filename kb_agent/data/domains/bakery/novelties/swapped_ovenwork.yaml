# Actions remapped: knead now bakes (facing the oven, 1 dough to 1 bread) and bake kneads
# (2 flour and 1 water to 1 dough, anywhere).
name: swapped_ovenwork
description: The actions knead and bake swap what they do.
world: bakery
rules:
  change:
    knead_dough: {action: bake}
    bake_bread: {action: knead}
ground_truth:
  changed_rules: [knead_dough, bake_bread]
  expected_failure: knead
  failure_kind: precondition
  solution: [bake, knead]
  notes: >-
    With 2 flour, 1 water and no dough, knead facing the oven does nothing (it needs dough
    now); bake makes the dough, and knead, still facing the oven, bakes it.
