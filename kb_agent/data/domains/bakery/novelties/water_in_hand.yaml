# A new precondition over symbols the KB already has (an item held): kneading works only with
# the water selected. The bakery plan selects nothing: it fails at `knead`.
name: water_in_hand
description: Kneading needs the water selected.
world: bakery
rules:
  change:
    knead_dough:
      when: {selected: water}
ground_truth:
  changed_rules: [knead_dough]
  expected_failure: knead
  failure_kind: precondition
  solution: [select water, knead]
  notes: >-
    knead with 2 flour and 1 water, nothing selected, does nothing ("no rule applies"). The
    bakery domain has no operator that selects, so the KB must take `select water` from the
    env's actions. The last water used up, nothing is selected; every later knead needs the
    water drawn and selected again.
