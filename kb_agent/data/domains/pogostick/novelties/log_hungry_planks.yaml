# A higher numeric requirement where 2x the old amount is more than the map holds: a
# craft_plank takes 2 tree logs for its 4 planks. The task needs 10 planks (tap 4, two
# craft_stick 4, pogo stick 2), i.e. 3 craft_plank, i.e. 6 logs, and a new map has 5
# trees: no pogo stick can be made on any map. The pogostick plan fails at its first
# `craft_plank` (1 log).
name: log_hungry_planks
description: Crafting planks takes 2 tree logs instead of 1, more wood than the map holds.
world: pogostick
rules:
  change:
    craft_plank:                                        # 2x the logs, same yield
      do: {inventory: {tree_log: -2, plank: 4}}
ground_truth:
  changed_rules: [craft_plank]
  expected_failure: craft_plank
  failure_kind: precondition
  solution: [approach tree, break, craft_plank]
  # craft_plank with its true requirement and effects
  learned_operator:
    preconditions: ["(>= (inventory tree_log) 2)"]
    effects: ["(decrease (inventory tree_log) 2)", "(increase (inventory plank) 4)"]
  notes: >-
    With 1 log craft_plank does nothing ("no rule applies"); a second log makes it work.
    The task itself cannot be done: 5 trees make at most 2 craft_plank (8 planks, one log
    left over), 2 fewer than the tap, the 5 sticks and the pogo stick need. The solution
    recovers the failed step only; nothing recovers the goal, and a planner told the true
    requirement finds no plan.
