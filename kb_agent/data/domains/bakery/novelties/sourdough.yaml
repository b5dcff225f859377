# A new ingredient from a new source, behind a deep setup: dough now also takes 1 starter.
# Starter is made only by the new action `ferment`, facing a crock, with flour and water
# carried and honey selected (it takes 1 of each). Honey comes from a beehive by the new
# action `gather` (the hive stays). The bakery plan fails at `knead`; the starter needs
# honey gathered and selected, a second bucket of water, a third flour ground and the crock
# faced: eleven steps of setup before the knead.
name: sourdough
description: Dough also needs a starter, fermented at a crock from flour, water and selected honey.
world: bakery
entities:
  beehive: {count: 1, glyph: "h", color: [240, 180, 30]}
  crock: {count: 1, glyph: "c", color: [170, 130, 90]}
items: [honey, starter]
actions: [gather, ferment]
rules:
  add:
    - name: gather_honey
      action: gather
      when: {facing: beehive}
      do: {inventory: {honey: 1}}
    - name: ferment_starter     # two things carried, a third selected, the crock in front
      action: ferment
      when: {facing: crock, selected: honey}
      do: {inventory: {flour: -1, water: -1, honey: -1, starter: 1}}
  change:
    knead_dough:
      do: {inventory: {flour: -2, water: -1, starter: -1, dough: 1}}
ground_truth:
  new_entities: [beehive, crock]
  new_items: [honey, starter]
  new_actions: [gather, ferment]
  added_rules: [gather_honey, ferment_starter]
  changed_rules: [knead_dough]
  expected_failure: knead
  failure_kind: precondition
  solution: [approach beehive, gather, approach well, draw_water, approach wheat, harvest,
             approach mill, grind, select honey, approach crock, ferment, knead]
  notes: >-
    knead with 2 flour and 1 water does nothing ("no rule applies"). ferment does nothing
    unless the crock is faced, honey selected, and at least 1 flour and 1 water are carried;
    it uses 1 of each, so the dough's 2 flour and 1 water must be there besides (a second
    unit of water, the bucket holds 2, and a third flour). The honey used up, nothing is
    selected.
