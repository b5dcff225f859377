# A new precondition with a new item (NovelGym's kibt): a chest lies in the world, and
# breaking it leaves a key; the trader trades only with an agent that holds a key in its
# inventory (not necessarily selected; trading keeps it). The trading plan fails at `trade`.
name: key_to_trade
description: Trading needs a key, found by breaking the chest in the world.
world: trading
entities:
  chest: {count: 1, glyph: "K", color: [230, 180, 20]}
items: [key]
rules:
  add:
    - name: open_chest
      action: break
      when: {facing: chest}
      do: {faced: air, inventory: {key: 1}}
  change:
    trade_rubber:
      when: {at_least: {key: 1}}
ground_truth:
  new_entities: [chest]
  new_items: [key]
  added_rules: [open_chest]
  changed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [approach chest, break, approach trader, trade]
  # trade with its new requirement
  learned_operator:
    preconditions: ["(facing trader)", "(>= (inventory key) 1)"]
    effects: ["(increase (inventory rubber) 1)", "(decrease (inventory plank) 2)"]
  notes: >-
    Without a key trade does nothing ("no rule applies"); the chest is new in the world
    counts, and breaking it (the chest becomes free space) gives the key, which every later
    trade needs and none uses up.
