# A new precondition needing a new item: tapping a tree for rubber needs a knife, which lies
# in the world (`break` facing it collects it) and must be selected; the tree tap is still
# needed, in the inventory. The pogostick plan fails at `extract_rubber` (tap selected, no knife).
name: knife_to_tap
description: Extracting rubber needs a knife, collected from the map and selected (and the tree tap held).
world: pogostick
entities:
  knife: {count: 1, glyph: "k", color: [190, 190, 205]}
items: [knife]
rules:
  add:
    - name: collect_knife
      action: break
      when: {facing: knife}
      do: {faced: air, inventory: {knife: 1}}
  change:
    extract_rubber:
      when: {selected: knife, at_least: {knife: 1, tree_tap: 1}}
ground_truth:
  new_entities: [knife]
  new_items: [knife]
  added_rules: [collect_knife]
  changed_rules: [extract_rubber]
  expected_failure: extract_rubber
  failure_kind: precondition
  solution: [approach knife, break, select knife, approach tree, extract_rubber]
  # the solution as one operator standing in for extract_rubber (as axe_to_break's for break)
  learned_operator:
    preconditions: ["(facing tree)", "(>= (inventory tree_tap) 1)"]
    effects: ["(increase (inventory rubber) 1)"]
    # selecting the knife deselects the tree tap; the knife's cell becomes free space
    side_effects: ["(holding knife)", "(not (holding tree_tap))", "(not (holding air))",
                   "(not (holding tree_log))", "(not (holding plank))", "(not (holding stick))",
                   "(not (holding rubber))", "(increase (inventory knife) 1)", "(decrease (world knife) 1)",
                   "(increase (world air) 1)"]
  notes: >-
    extract_rubber facing a tree with the tree tap selected does nothing ("no rule applies");
    it works with the knife selected and the tree tap in the inventory, so the tap is no
    longer what is held.
