# A higher numeric requirement: crafting sticks takes 4 planks, not 2 (still 4 sticks). The
# plan's 12 planks go 8 to sticks and 4 to the tree tap, none left for the pogo stick: the
# pogostick plan fails at `craft_pogo_stick` (the monitor sees each craft_stick take 2 planks
# more than expected).
name: thick_sticks
description: Crafting sticks takes 4 planks instead of 2.
world: pogostick
rules:
  change:
    craft_stick:
      do: {inventory: {plank: -4, stick: 4}}
ground_truth:
  changed_rules: [craft_stick]
  expected_failure: craft_pogo_stick
  failure_kind: unexpected_effect
  solution: [approach tree, break, craft_plank, approach crafting_table, craft_pogo_stick]
  # craft_stick with its true requirement and effects
  learned_operator:
    preconditions: ["(>= (inventory plank) 4)"]
    effects: ["(decrease (inventory plank) 4)", "(increase (inventory stick) 4)"]
  notes: >-
    Each craft_stick leaves 2 planks fewer than the domain predicts (an unexpected effect
    that does not block it); craft_pogo_stick then finds 0 of its 2 planks ("no rule
    applies"). One more tree (2 of the 5 are left) gives the planks.
