# Trees no longer yield to bare hands: an axe lies in the world, and breaking a tree needs
# it collected and selected. The pogostick plan fails at its first `break`.
name: axe_to_break
description: Breaking a tree needs an axe, collected from the map and selected.
world: pogostick
entities:
  axe: {count: 1, glyph: "a", color: [200, 200, 210]}
items: [axe]
rules:
  add:
    - name: collect_axe
      action: break
      when: {facing: axe}
      do: {faced: air, inventory: {axe: 1}}
  change:
    break_tree:
      when: {selected: axe, at_least: {axe: 1}}
ground_truth:
  new_entities: [axe]
  new_items: [axe]
  added_rules: [collect_axe]
  changed_rules: [break_tree]
  expected_failure: break
  failure_kind: precondition
  solution: [approach axe, break, select axe, approach tree, break]
  notes: break facing a tree does nothing unless the axe is in the inventory and selected.
