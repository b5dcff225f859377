# A beneficial shortcut: 2 woodpiles lie in the world; `chop` facing one takes it (+3 wood,
# the cell becomes free), more than a tree gives.
name: woodpile
description: Two woodpiles of 3 wood each; chop one to take it.
world: pottery
entities:
  woodpile: {count: 2, glyph: "=", color: [140, 90, 50]}
rules:
  add:
    - name: take_woodpile
      action: chop
      when: {facing: woodpile}
      do: {faced: air, inventory: {wood: 3}}
ground_truth:
  new_entities: [woodpile]
  added_rules: [take_woodpile]
  expected_failure: null
  failure_kind: none
  solution: [approach woodpile, chop]
  notes: >-
    Nothing fails; the woodpiles appear in the world counts, and one stands in for a tree
    to chop.
