# Fewer sources and a new action that places one, with a spatial condition: a new map holds
# 1 wheat; harvesting a wheat also gives 1 seed, and the new action `sow` plants a seed as a
# wheat on the faced free cell, only where every cell within 1 of it (king moves) is free,
# the agent's own excepted. The bakery plan fails at its second `approach` of a wheat (none
# on the map).
name: sown_wheat
description: One wheat only; harvest gives a seed, sown as wheat where a free cell is all round it.
world: bakery
counts: {wheat: 1}
items: [seed]
actions: [sow]
rules:
  add:
    - name: sow_seed
      action: sow
      when: {facing: air, clear_within: 1}
      do: {faced: wheat, inventory: {seed: -1}}
  change:
    harvest_wheat:
      do: {inventory: {grain: 2, seed: 1}}
ground_truth:
  new_items: [seed]
  new_actions: [sow]
  added_rules: [sow_seed]
  changed_rules: [harvest_wheat]
  expected_failure: approach
  failure_kind: precondition
  solution: [left, left, sow, harvest]
  notes: >-
    info["world"] shows 1 wheat. The plan harvests it (2 grain and a seed, an item new to
    the KB), grinds, and finds no wheat for its second flour. Sown where the 3x3 block
    around the faced cell is free (the agent's own cell excepted), the seed is a wheat at
    once, and harvesting it gives the grain and a seed again. The solution turns round from
    the mill; the cell behind has that room on most maps (27 of seeds 0-39), elsewhere the
    agent must walk into the open first. Sowing with a wall or another entity that close
    does nothing ("no rule applies"; facing anything but free space, "nothing to sow").
