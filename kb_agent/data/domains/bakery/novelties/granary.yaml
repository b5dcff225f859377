# A source removed, a new entity and a new action supplying the same resource: the wheat
# gives no grain any more (harvest has no rule left); a granary stands in the world and the
# new action `scoop` facing it gives 2 grain (the granary stays). The bakery plan fails at
# `harvest`.
name: granary
description: Wheat cannot be harvested; the new action scoop takes 2 grain from a granary.
world: bakery
entities:
  granary: {count: 1, glyph: "G", color: [200, 170, 90]}
actions: [scoop]
rules:
  add:
    - name: scoop_grain
      action: scoop
      when: {facing: granary}
      do: {inventory: {grain: 2}}
  remove: [harvest_wheat]
ground_truth:
  new_entities: [granary]
  new_actions: [scoop]
  added_rules: [scoop_grain]
  removed_rules: [harvest_wheat]
  expected_failure: harvest
  failure_kind: precondition
  solution: [approach granary, scoop]
  notes: >-
    harvest has no rule left, so it never has an effect ("no rule applies"); the wheat
    stays standing. scoop facing the granary gives 2 grain, any number of times.
