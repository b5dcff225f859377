# A beneficial shortcut: a chest lies in the world; breaking it gives 4 sticks and 1 rubber.
name: chest
description: A chest holding 4 sticks and 1 rubber; break it to take them.
world: pogostick
entities:
  chest: {count: 1, glyph: "$", color: [230, 180, 20]}
rules:
  add:
    - name: open_chest
      action: break
      when: {facing: chest}
      do: {faced: air, inventory: {stick: 4, rubber: 1}}
ground_truth:
  new_entities: [chest]
  added_rules: [open_chest]
  expected_failure: null
  failure_kind: none
  solution: [approach chest, break]
  notes: >-
    Nothing fails; a chest appears in the world counts and breaking it saves crafting
    sticks and extracting rubber.
