# A higher numeric requirement of 1.5x: crafting sticks takes 3 planks, not 2 (still 4
# sticks). The plan's 12 planks cover it: 6 go to its two craft_stick, 4 to the tap and the
# last 2 to the pogo stick, so the pogostick plan still reaches the goal, with an unexpected
# effect at each craft_stick.
name: stout_sticks
description: Crafting sticks takes 3 planks instead of 2.
world: pogostick
rules:
  change:
    craft_stick:                                        # 1.5x the planks, same yield
      do: {inventory: {plank: -3, stick: 4}}
ground_truth:
  changed_rules: [craft_stick]
  expected_failure: null
  failure_kind: unexpected_effect
  # craft_stick with its true requirement and effects
  learned_operator:
    preconditions: ["(>= (inventory plank) 3)"]
    effects: ["(decrease (inventory plank) 3)", "(increase (inventory stick) 4)"]
  notes: >-
    Each craft_stick takes one plank more than the domain predicts (an unexpected effect
    that does not block it); the plan had exactly 2 planks to spare, so it ends with 0
    planks and the pogo stick. With 2 planks craft_stick does nothing ("no rule applies"):
    a plan crafting sticks from its first log's last 2 planks would fail there.
