# Two changes at once. A renamed item: harvesting wheat gives 2 kernels, no grain, and
# grinding takes 2 kernels where it took grain (grain is made by nothing any more). And a
# new ingredient from a new source: dough also takes 1 salt, chipped from a salt rock by the
# new action `chip` (the rock stays). The bakery plan grinds its kernels into flour as
# before and fails at `knead` (no salt); the monitor sees the missing grain already at
# `harvest`.
name: kernels_and_salt
description: Harvest gives kernels, not grain (grind takes them); dough also needs salt from a salt rock.
world: bakery
entities:
  salt_rock: {count: 1, glyph: "s", color: [235, 235, 245]}
items: [kernel, salt]
actions: [chip]
rules:
  add:
    - name: chip_salt
      action: chip
      when: {facing: salt_rock}
      do: {inventory: {salt: 1}}
  change:
    harvest_wheat:              # the renamed item: what gave grain gives kernels ...
      do: {inventory: {kernel: 2}}
    grind_grain:                # ... and what took grain takes kernels
      do: {inventory: {kernel: -2, flour: 1}}
    knead_dough:                # the new ingredient
      do: {inventory: {flour: -2, water: -1, salt: -1, dough: 1}}
ground_truth:
  new_entities: [salt_rock]
  new_items: [kernel, salt]
  new_actions: [chip]
  added_rules: [chip_salt]
  changed_rules: [harvest_wheat, grind_grain, knead_dough]
  expected_failure: knead
  failure_kind: missing_effect
  solution: [approach salt_rock, chip, knead]
  notes: >-
    harvest still removes the wheat but gives kernels, an item new to the KB (missing
    effect: no grain); grind, which the KB thinks needs grain, works with the kernels and
    gives flour as before. knead with 2 flour and 1 water does nothing without salt ("no
    rule applies"); chip facing the salt rock gives 1 salt, any number of times.
