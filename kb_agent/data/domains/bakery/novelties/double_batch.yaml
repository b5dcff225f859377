# A non-blocking effect change: kneading gives 2 dough instead of 1 (same flour and water).
name: double_batch
description: Kneading yields 2 dough.
world: bakery
rules:
  change:
    knead_dough:
      do: {inventory: {flour: -2, water: -1, dough: 2}}
ground_truth:
  changed_rules: [knead_dough]
  expected_failure: null
  failure_kind: unexpected_effect
  # knead with its true effects
  learned_operator:
    preconditions: ["(>= (inventory flour) 2)", "(>= (inventory water) 1)"]
    effects: ["(decrease (inventory flour) 2)", "(decrease (inventory water) 1)",
              "(increase (inventory dough) 2)"]
  notes: >-
    The plan still reaches the goal; after knead the inventory holds one dough more than the
    domain predicts (an unexpected, beneficial effect), left over at the end.
