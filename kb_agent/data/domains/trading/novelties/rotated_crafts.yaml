# Actions remapped in a three-way rotation, one of them bound to an entity: craft_plank now
# makes the trade (facing the trader, 2 planks for 1 rubber), craft_stick turns a log into 4
# planks, and trade turns 2 planks into 4 sticks, anywhere. The trading plan fails at its
# first `craft_plank` (facing the table with a log).
name: rotated_crafts
description: The actions craft_plank, craft_stick and trade rotate what they do.
world: trading
rules:
  change:
    craft_plank: {action: craft_stick}                  # craft_stick: log -> 4 planks
    craft_stick: {action: trade}                        # trade: 2 planks -> 4 sticks
    trade_rubber: {action: craft_plank}                 # craft_plank: the trader's deal
ground_truth:
  changed_rules: [craft_plank, craft_stick, trade_rubber]
  expected_failure: craft_plank
  failure_kind: precondition
  solution: [craft_stick]
  notes: >-
    With only a log, facing the table, craft_plank does nothing (it trades now, facing the
    trader with 2 planks); craft_stick turns the log into 4 planks. Facing the trader,
    trade then makes sticks and craft_plank buys the rubber.
