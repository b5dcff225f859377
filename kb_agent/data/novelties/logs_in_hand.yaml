# A new precondition over symbols the KB already has (an item held): craft_plank works only
# with a tree log selected. The plan selects nothing before crafting: the pogostick plan
# fails at its first `craft_plank`.
name: logs_in_hand
description: Crafting planks needs the tree log selected.
world: pogostick
rules:
  change:
    craft_plank:
      when: {selected: tree_log}
ground_truth:
  changed_rules: [craft_plank]
  expected_failure: craft_plank
  failure_kind: precondition
  solution: [select tree_log, craft_plank]
  # the solution as one operator standing in for craft_plank
  learned_operator:
    preconditions: ["(>= (inventory tree_log) 1)"]
    effects: ["(decrease (inventory tree_log) 1)", "(increase (inventory plank) 4)"]
    # the log stays selected while logs are left; the last one used, nothing is selected
    side_effects: ["(holding tree_log)", "(not (holding air))", "(holding air)",
                   "(not (holding tree_log))", "(not (holding tree_tap))", "(not (holding plank))",
                   "(not (holding stick))", "(not (holding rubber))"]
  notes: >-
    craft_plank with the log in the inventory but not selected does nothing ("no rule
    applies"); each log used up deselects it, so every later craft_plank of the plan needs
    select tree_log first.
