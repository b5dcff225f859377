# An entity state with a capacity: the oven bakes only while `hot`, and each bake leaves it
# cold again. `stoke` facing a cold oven burns 3 wood and makes it hot. Wood comes from a
# woodpile by the new action `gather_wood` (the pile stays), 1 unit carried at most, or 3
# with a wood basket (lying in the world; harvest facing it picks it up). A new map's oven
# is cold: the bakery plan fails at `bake`.
name: cold_oven
description: The oven must be stoked with 3 wood before each bake; carrying 3 wood needs a basket.
world: bakery
entities:
  woodpile: {count: 1, glyph: "=", color: [130, 90, 50]}
  wood_basket: {count: 1, glyph: "u", color: [210, 180, 120]}
items: [wood, basket]
actions: [gather_wood, stoke]
states: [hot]
rules:
  add:
    - name: collect_basket
      action: harvest
      when: {facing: wood_basket}
      do: {faced: air, inventory: {basket: 1}}
    - name: gather_wood_in_basket
      action: gather_wood
      when: {facing: woodpile, at_least: {basket: 1}, less_than: {wood: 3}}
      do: {inventory: {wood: 1}}
    - name: gather_wood
      action: gather_wood
      when: {facing: woodpile, less_than: {wood: 1}}
      do: {inventory: {wood: 1}}
    - name: stoke_oven
      action: stoke
      when: {facing: oven, faced_lacks: [hot]}
      do: {inventory: {wood: -3}, add_faced_states: [hot]}
  change:
    bake_bread:                 # only in a hot oven, which the bake cools
      when: {faced_has: [hot]}
      do: {remove_faced_states: [hot]}
ground_truth:
  new_entities: [woodpile, wood_basket]
  new_items: [wood, basket]
  new_actions: [gather_wood, stoke]
  new_states: [hot]
  added_rules: [collect_basket, gather_wood_in_basket, gather_wood, stoke_oven]
  changed_rules: [bake_bread]
  expected_failure: bake
  failure_kind: precondition
  solution: [approach wood_basket, harvest, approach woodpile, gather_wood, gather_wood,
             gather_wood, approach oven, stoke, bake]
  notes: >-
    bake facing the cold oven with 1 dough does nothing ("no rule applies"); info states
    show no hot oven. Without the basket only 1 wood can be carried, never the 3 stoke
    needs. After a bake the oven is cold again (the `hot` state gone), so every loaf needs
    3 more wood.
