# A station the agent places, with a spatial condition: no crafting table stands on a new
# map; the new action `build_table`, facing free ground with every cell within 1 of it
# (king moves) free, the agent's own excepted, takes 4 planks and puts a crafting table on
# the faced cell. The pogostick plan fails at `approach` (approach crafting_table: none on
# the map).
name: build_table
description: No crafting table on the map; the new action build_table puts one on clear ground for 4 planks.
world: pogostick
counts: {crafting_table: 0}
actions: [build_table]
rules:
  add:
    - name: build_table                                 # a table on the faced cell, room all round it
      action: build_table
      when: {facing: air, clear_within: 1}
      do: {faced: crafting_table, inventory: {plank: -4}}
ground_truth:
  new_actions: [build_table]
  added_rules: [build_table]
  expected_failure: approach
  failure_kind: precondition
  solution: [left, left, build_table, craft_tree_tap]
  notes: >-
    info["world"] shows 0 crafting tables, so no plan exists from the start. The plan gets
    its logs, planks and sticks, then cannot approach a table. Built where the 3x3 block
    around the faced cell is free, the table stands there and is faced, so craft_tree_tap
    works at once. The solution turns round from where the third tree stood; the cell
    behind has that room on most maps (the plan's path came through it), elsewhere the agent
    must walk into the open first. Facing a cell with a wall, a tree or any other entity
    within one cell of it, build_table does nothing ("no rule applies"). The table's 4
    planks leave the tap's 4 and none for the pogo stick: one of the 2 trees left is felled
    for its 2, the other tapped for the rubber.
