# A new precondition over symbols the KB already has (an entity faced): kneading works only
# facing the well (the KB has it need nothing but flour and water). The bakery plan kneads
# facing the oven: it fails at `knead`.
name: knead_by_the_well
description: Kneading needs the well in front.
world: bakery
rules:
  change:
    knead_dough:
      when: {facing: well}
ground_truth:
  changed_rules: [knead_dough]
  expected_failure: knead
  failure_kind: precondition
  solution: [approach well, knead]
  # the solution as one operator standing in for knead
  learned_operator:
    preconditions: ["(>= (inventory flour) 2)", "(>= (inventory water) 1)"]
    effects: ["(decrease (inventory flour) 2)", "(decrease (inventory water) 1)",
              "(increase (inventory dough) 1)"]
    side_effects: ["(facing well)", "(not (facing oven))", "(not (facing mill))",
                   "(not (facing air))", "(not (facing wheat))"]
  notes: >-
    knead facing anything but the well does nothing ("nothing to knead"); at the well it
    works as before. The plan's bake then needs the oven approached again.
