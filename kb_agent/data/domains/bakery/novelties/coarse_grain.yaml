# A higher numeric requirement, 1.5x: grinding takes 3 grain, not 2 (still 1 flour). A harvest
# gives 2 grain, so the bakery plan comes to the mill with 2 and fails at its first `grind`,
# with the KB's precondition (2 grain) true and nothing new to face or hold.
name: coarse_grain
description: Grinding takes 3 grain for 1 flour instead of 2.
world: bakery
rules:
  change:
    grind_grain:
      do: {inventory: {grain: -3, flour: 1}}
ground_truth:
  changed_rules: [grind_grain]
  expected_failure: grind
  failure_kind: precondition
  solution: [approach wheat, harvest, approach mill, grind]
  # grind with its true requirement and effects
  learned_operator:
    preconditions: ["(facing mill)", "(>= (inventory grain) 3)"]
    effects: ["(decrease (inventory grain) 3)", "(increase (inventory flour) 1)"]
  notes: >-
    With 2 grain grind does nothing ("no rule applies"). One more harvest gives 4 grain;
    the grind leaves 1, so the plan's next harvest brings 3 and its second grind works. The
    6 wheat give 12 grain, 4 flour: enough for the 2 the dough needs.
