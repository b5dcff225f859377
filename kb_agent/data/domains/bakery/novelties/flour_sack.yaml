# A beneficial shortcut: a sack of flour lies in the world; harvest facing it takes its 2
# flour (the sack is gone).
name: flour_sack
description: A sack holding 2 flour; harvest it to take them.
world: bakery
entities:
  flour_sack: {count: 1, glyph: "f", color: [240, 230, 200]}
rules:
  add:
    - name: open_sack
      action: harvest
      when: {facing: flour_sack}
      do: {faced: air, inventory: {flour: 2}}
ground_truth:
  new_entities: [flour_sack]
  added_rules: [open_sack]
  expected_failure: null
  failure_kind: none
  solution: [approach flour_sack, harvest]
  notes: >-
    Nothing fails; a flour sack appears in the world counts and harvesting it saves two
    harvests of wheat and two grinds.
