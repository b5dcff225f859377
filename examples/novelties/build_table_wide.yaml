# A held-out variant (not shipped, not in the suite): build_table's station, with room of 2 cells
# all round the faced cell (a free 5x5 block), past the two cells per LiDAR beam that the
# agent's places read. Run it with kb-agent run pogostick --novelty examples/novelties/build_table_wide.yaml
name: build_table_wide
description: No crafting table; build_table puts one on ground clear for 2 cells all round.
world: pogostick
counts: {crafting_table: 0}
actions: [build_table]
rules:
  add:
    - name: build_table
      action: build_table
      when: {facing: air, clear_within: 2}
      do: {faced: crafting_table, inventory: {plank: -4}}
ground_truth:
  new_actions: [build_table]
  added_rules: [build_table]
  expected_failure: approach
  failure_kind: precondition
  solution: [build_table]
  notes: held-out variant of build_table with room of 2 cells, beyond the 2 cells the agent reads per beam ahead.
