# A known action yielding a new item that a new action turns into the old one, on a crafted
# tool rather than a raw resource: craft_tree_tap gives a tap blank, not a tree tap (planks
# and sticks used as before); the new action `bore` turns 1 tap blank into 1 tree tap,
# anywhere. The monitor sees the tap missing at `craft_tree_tap`; the pogostick plan fails at
# the next step, `select` tree_tap (not in inventory).
name: tap_blank
description: Crafting the tree tap yields a tap blank; the new action bore turns it into a tree tap.
world: pogostick
items: [tap_blank]
actions: [bore]
rules:
  add:
    - name: bore_tap                                    # the blank is bored through: a working tap
      action: bore
      do: {inventory: {tap_blank: -1, tree_tap: 1}}
  change:
    craft_tree_tap:                                     # same cost, an unfinished tap
      do: {inventory: {plank: -4, stick: -1, tap_blank: 1}}
ground_truth:
  new_items: [tap_blank]
  new_actions: [bore]
  added_rules: [bore_tap]
  changed_rules: [craft_tree_tap]
  expected_failure: select
  failure_kind: missing_effect
  solution: [bore, select tree_tap]
  # craft_tree_tap with its true effects
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory plank) 4)", "(>= (inventory stick) 1)"]
    effects: ["(decrease (inventory plank) 4)", "(decrease (inventory stick) 1)",
              "(increase (inventory tap_blank) 1)"]
  notes: >-
    craft_tree_tap still takes its planks and stick but gives a tap blank, an item new to
    the KB (missing_effect: no tree tap); select tree_tap then has nothing to select ("not
    in inventory"). bore works anywhere and needs nothing but the blank; the tree tap it
    gives is the old one, tapped as before.
