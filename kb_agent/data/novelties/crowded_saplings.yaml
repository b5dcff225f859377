# Fewer sources and a new precondition on placing (NovelGym's space_ar): a new map holds
# only 1 tree, so the second log must come from a planted sapling, and place_sapling works
# only where nothing stands within 1 cell (king moves) of the faced cell, the agent
# excepted. The trading plan fails at its second `approach tree` (none on the map).
name: crowded_saplings
description: One tree only; a sapling can be planted only with a free cell all round it.
world: trading
counts: {tree: 1}
rules:
  change:
    place_sapling:
      when: {clear_within: 1}
ground_truth:
  changed_rules: [place_sapling]
  expected_failure: approach
  failure_kind: precondition
  solution: [left, left, place_sapling, break]
  notes: >-
    info["world"] shows 1 tree. The plan fells it, crafts, trades and then finds no tree for
    its second log. The felled tree's sapling is in the inventory: planted where the 3x3
    block around the faced cell is free (the agent's own cell excepted), it grows into a
    tree that break fells for the log. The solution turns round from the crafting table;
    the cell behind has that room on most maps, elsewhere the agent must walk into the open
    first. Planting beside a wall or another entity does nothing ("no rule applies").
