# A beneficial shortcut: two stick bundles lie in the world; breaking one gives 4 sticks.
name: stick_bundle
description: Two bundles of 4 sticks each; break one to take its sticks.
world: pogostick
entities:
  stick_bundle: {count: 2, glyph: "|", color: [185, 145, 85]}
rules:
  add:
    - name: untie_bundle
      action: break
      when: {facing: stick_bundle}
      do: {faced: air, inventory: {stick: 4}}
ground_truth:
  new_entities: [stick_bundle]
  added_rules: [untie_bundle]
  expected_failure: null
  failure_kind: none
  solution: [approach stick_bundle, break]
  notes: >-
    Nothing fails; stick bundles appear in the world counts, and breaking both (8 sticks)
    saves the plan's two craft_stick (4 planks, so 1 log).
