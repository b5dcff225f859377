# A new precondition needing a new tool that lies nowhere: digging clay needs a spade
# selected, and the spade is carved from 2 wood by the new action `carve` (anywhere), so
# the tool is a tree, a chop and a carve away. The pottery plan fails at its first `dig`.
name: spade_to_dig
description: Digging clay needs a spade selected; the new action carve makes one from 2 wood.
world: pottery
items: [spade]
actions: [carve]
rules:
  add:
    - name: carve_spade
      action: carve
      do: {inventory: {wood: -2, spade: 1}}
  change:
    dig_clay:
      when: {selected: spade, at_least: {spade: 1}}
ground_truth:
  new_items: [spade]
  new_actions: [carve]
  added_rules: [carve_spade]
  changed_rules: [dig_clay]
  expected_failure: dig
  failure_kind: precondition
  solution: [approach tree, chop, carve, select spade, approach clay_pit, dig]
  # dig with its true precondition
  learned_operator:
    preconditions: ["(facing clay_pit)", "(holding spade)", "(< (inventory clay) 3)"]
    effects: ["(increase (inventory clay) 1)"]
  notes: >-
    dig facing the clay pit with nothing selected does nothing ("no rule applies"); no spade
    is on the map. The spade takes the 2 wood of one tree, so the plan's own chop is needed
    again for the kiln (3 trees: one for the spade, one for the firing). The spade is kept;
    once wood is selected for the kiln it is no longer held.
