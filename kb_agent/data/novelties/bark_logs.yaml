# A known action yielding a new item that a new action converts into the old one: breaking
# a tree gives 1 bark, not a log; the new action `strip` turns 1 bark into 1 tree log. The
# pogostick plan fails at its first `craft_plank` (no log); the monitor sees the missing log
# already at `break`.
name: bark_logs
description: Breaking a tree yields bark; the new action strip turns 1 bark into 1 tree log.
world: pogostick
items: [bark]
actions: [strip]
rules:
  add:
    - name: strip_bark
      action: strip
      do: {inventory: {bark: -1, tree_log: 1}}
  change:
    break_tree:
      do: {inventory: {bark: 1}}
ground_truth:
  new_items: [bark]
  new_actions: [strip]
  added_rules: [strip_bark]
  changed_rules: [break_tree]
  expected_failure: craft_plank
  failure_kind: missing_effect
  solution: [strip, craft_plank]
  # break with its true effects
  learned_operator:
    preconditions: ["(facing tree)"]
    effects: ["(increase (inventory bark) 1)", "(decrease (world tree) 1)", "(facing air)",
              "(not (facing tree))"]
    side_effects: ["(increase (world air) 1)"]
  notes: >-
    break still fells the tree but gives bark, an item new to the KB (missing_effect: no
    log); craft_plank then has no log ("no rule applies"). strip works anywhere; every later
    break of the plan needs a strip before its craft_plank.
