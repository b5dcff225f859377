# A source replaced by one the agent must grow: the trader sells no rubber any more
# (trade_rubber is gone), and a planted sapling grows into a rubber tree, not a tree; the
# new action `tap` facing a rubber tree gives 1 rubber (the tree stays). No rubber tree
# stands on a new map. The trading plan fails at `trade`.
name: rubber_saplings
description: The trader sells no rubber; a planted sapling grows a rubber tree, tapped for rubber.
world: trading
entities:
  rubber_tree: {glyph: "R", color: [110, 70, 30]}       # none on a new map: only grown
actions: [tap]
rules:
  add:
    - name: tap_rubber_tree                             # rubber from a grown rubber tree
      action: tap
      when: {facing: rubber_tree}
      do: {inventory: {rubber: 1}}
  change:
    place_sapling:                                      # a sapling now grows a rubber tree
      do: {faced: rubber_tree}
  remove: [trade_rubber]
ground_truth:
  new_entities: [rubber_tree]
  new_actions: [tap]
  added_rules: [tap_rubber_tree]
  changed_rules: [place_sapling]
  removed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [left, left, place_sapling, tap]
  notes: >-
    trade has no rule left ("no rule applies"); no rubber tree is on the map, only the
    action to approach one. The felled tree's sapling is in the inventory: planted on a
    free cell it grows a rubber tree, which tap turns into rubber as often as asked.
    The solution turns round from the trader and plants in the cell behind, free on most
    maps (the approach often came through it); where it is taken, any free cell in front
    does. Planting no longer grows trees for logs.
