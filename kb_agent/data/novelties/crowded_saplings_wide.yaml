# crowded_saplings with more room needed (NovelGym's space_ar_hard): 1 tree on a new map,
# and place_sapling works only where nothing stands within 2 cells (king moves) of the
# faced cell, the agent excepted: a 5x5 block of free space. The trading plan fails at
# its second `approach tree` (none on the map).
name: crowded_saplings_wide
description: One tree only; a sapling can be planted only with 2 free cells all round it.
world: trading
counts: {tree: 1}
rules:
  change:
    place_sapling:
      when: {clear_within: 2}
ground_truth:
  changed_rules: [place_sapling]
  expected_failure: approach
  failure_kind: precondition
  solution: [left, left, forward, forward, place_sapling, break]
  notes: >-
    As crowded_saplings, but the 5x5 block around the faced cell must be free, so the cell
    must be 3 cells from the border and from every other entity. The solution turns round
    from the crafting table and walks 2 cells away from it first; on maps where that is not
    open ground the agent must look further.
