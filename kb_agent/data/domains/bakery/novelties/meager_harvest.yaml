# An effect change of a known action, a smaller yield: harvesting a wheat gives 1 grain, not
# 2. The bakery plan comes to the mill with 1 grain and fails at its first `grind`; the
# monitor sees the missing grain already at the first `harvest`.
name: meager_harvest
description: Harvesting a wheat yields 1 grain instead of 2.
world: bakery
rules:
  change:
    harvest_wheat:
      do: {inventory: {grain: 1}}
ground_truth:
  changed_rules: [harvest_wheat]
  expected_failure: grind
  failure_kind: missing_effect
  solution: [approach wheat, harvest, approach mill, grind]
  # harvest with its true effect
  learned_operator:
    preconditions: ["(facing wheat)"]
    effects: ["(increase (inventory grain) 1)", "(decrease (world wheat) 1)", "(facing air)",
              "(not (facing wheat))"]
    side_effects: ["(increase (world air) 1)"]
  notes: >-
    Every harvest gives 1 grain where the domain says 2 (missing effect at the first); grind
    with 1 grain does nothing ("no rule applies"). 2 flour now take 4 of the 6 wheat: after
    the solution the plan's second grind runs short the same way, and one more harvest
    recovers it.
