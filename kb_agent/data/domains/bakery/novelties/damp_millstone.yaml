# Two changes in one rule: grinding also takes 1 water (a new precondition over an item the
# KB knows), and gives 2 flour instead of 1 (an effect change). The bakery plan's first
# grind uses its only water and gives a flour more than expected; its second grind has no
# water: the plan fails at the second `grind` (the monitor sees the first grind's
# unexpected effects already).
name: damp_millstone
description: Grinding also takes 1 water and yields 2 flour.
world: bakery
rules:
  change:
    grind_grain:
      do: {inventory: {grain: -2, water: -1, flour: 2}}
ground_truth:
  changed_rules: [grind_grain]
  expected_failure: grind
  failure_kind: unexpected_effect
  solution: [approach well, draw_water, draw_water, approach mill, grind]
  # grind with its true requirements and effects
  learned_operator:
    preconditions: ["(facing mill)", "(>= (inventory grain) 2)", "(>= (inventory water) 1)"]
    effects: ["(decrease (inventory grain) 2)", "(decrease (inventory water) 1)",
              "(increase (inventory flour) 2)"]
  notes: >-
    The first grind takes the plan's 1 water and gives 2 flour (unexpected effects that do
    not block it); the second, with 2 grain and no water, does nothing ("no rule applies").
    The solution fills the bucket (2 units): one for the grind, one left for the dough.
    One grind would do for the 2 flour the dough needs, so a plan for the true rules
    harvests once.
