# A higher numeric requirement, three times the old one: the kiln now burns 3 wood a firing,
# not 1 (still fed from the hand, wood selected). The plan comes to the kiln with the 2 wood
# of one felled tree: the pottery plan fails at `fire`.
name: hot_kiln
description: Firing a pot in the kiln burns 3 wood instead of 1.
world: pottery
rules:
  change:
    fire_pot:
      do: {inventory: {wood: -3, pot: -1, fired_pot: 1}}
ground_truth:
  changed_rules: [fire_pot]
  expected_failure: fire
  failure_kind: precondition
  solution: [approach tree, chop, approach kiln, fire]
  # fire with its true requirement and effects
  learned_operator:
    preconditions: ["(facing kiln)", "(holding wood)", "(>= (inventory wood) 3)", "(>= (inventory pot) 1)"]
    effects: ["(decrease (inventory wood) 3)", "(decrease (inventory pot) 1)",
              "(increase (inventory fired_pot) 1)"]
  notes: >-
    With 2 wood selected and a pot, fire does nothing ("no rule applies"). A second tree
    (2 of the 3 left after the plan's) gives 4 wood; the wood stays selected, since its
    count never dropped to 0, and fire takes 3 of them.
