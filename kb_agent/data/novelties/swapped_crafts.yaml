# An action remapped: craft_plank now makes sticks and craft_stick makes planks.
name: swapped_crafts
description: The actions craft_plank and craft_stick swap what they do.
world: pogostick
rules:
  change:
    craft_plank: {action: craft_stick}
    craft_stick: {action: craft_plank}
ground_truth:
  changed_rules: [craft_plank, craft_stick]
  expected_failure: craft_plank
  failure_kind: precondition
  solution: [craft_stick]
  notes: >-
    With only a log, craft_plank does nothing (it needs 2 planks now); craft_stick turns
    the log into 4 planks.
