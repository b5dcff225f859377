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
  learned_operator:
    preconditions: ["(facing tree)"]
    effects: ["(increase (inventory tree_log) 1)", "(decrease (world tree) 1)",
              "(facing air)", "(not (facing tree))"]
    # selecting the axe deselects whatever was held
    side_effects: ["(holding axe)", "(not (holding air))", "(not (holding tree_log))",
                   "(not (holding plank))", "(not (holding stick))", "(not (holding tree_tap))",
                   "(not (holding rubber))", "(increase (inventory axe) 1)", "(decrease (world axe) 1)",
                   "(increase (world air) 1)", "(increase (world air) 2)"]
  notes: break facing a tree does nothing unless the axe is in the inventory and selected.
