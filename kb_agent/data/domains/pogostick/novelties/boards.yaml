# A renamed item: planks are now boards. craft_plank turns a log into 4 boards, and every
# rule that took planks (sticks, the tree tap, the pogo stick) takes boards in the same
# amounts; nothing gives or takes a plank any more. Nothing the plan does stops working, so
# the pogostick plan reaches the goal; the monitor sees no plank at its first `craft_plank`.
name: boards
description: Planks are renamed boards; craft_plank gives boards and every recipe takes them.
world: pogostick
items: [board]
rules:
  change:
    craft_plank:                                        # a log gives 4 boards, no planks
      do: {inventory: {tree_log: -1, board: 4}}
    craft_stick:                                        # each recipe takes boards where it took planks
      do: {inventory: {board: -2, stick: 4}}
    craft_tree_tap:
      do: {inventory: {board: -4, stick: -1, tree_tap: 1}}
    craft_pogo_stick:
      do: {inventory: {stick: -4, board: -2, rubber: -1, pogo_stick: 1}}
ground_truth:
  new_items: [board]
  changed_rules: [craft_plank, craft_stick, craft_tree_tap, craft_pogo_stick]
  expected_failure: null
  failure_kind: missing_effect
  # craft_plank with its true effect
  learned_operator:
    preconditions: ["(>= (inventory tree_log) 1)"]
    effects: ["(decrease (inventory tree_log) 1)", "(increase (inventory board) 4)"]
  notes: >-
    Every craft_plank gives 4 boards, an item new to the KB, and no plank (missing_effect);
    craft_stick, craft_tree_tap and craft_pogo_stick take boards in the amounts they took
    planks, so each still works and the plan reaches the goal with the 2 boards it would
    have had as planks. The plank count stays 0 for the whole episode.
