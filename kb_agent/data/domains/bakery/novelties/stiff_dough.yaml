# A higher numeric requirement, 1.5x: kneading takes 3 flour, not 2 (water and dough as
# before). The bakery plan grinds 2 flour and fails at `knead`, the KB's precondition true.
name: stiff_dough
description: Kneading takes 3 flour instead of 2.
world: bakery
rules:
  change:
    knead_dough:
      do: {inventory: {flour: -3, water: -1, dough: 1}}
ground_truth:
  changed_rules: [knead_dough]
  expected_failure: knead
  failure_kind: precondition
  solution: [approach wheat, harvest, approach mill, grind, knead]
  # knead with its true requirement and effects
  learned_operator:
    preconditions: ["(>= (inventory flour) 3)", "(>= (inventory water) 1)"]
    effects: ["(decrease (inventory flour) 3)", "(decrease (inventory water) 1)",
              "(increase (inventory dough) 1)"]
  notes: >-
    With 2 flour and 1 water knead does nothing ("no rule applies"). A third wheat ground
    gives the third flour; knead works anywhere, so the solution kneads at the mill and the
    plan's bake then needs the oven approached again.
