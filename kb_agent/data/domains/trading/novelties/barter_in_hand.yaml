# Two changes at once, an action replaced and a new precondition of known symbols: `trade`
# does nothing any more; the new action `barter`, facing the trader with a plank selected,
# makes the old deal (2 planks for 1 rubber). The trading plan fails at `trade`.
name: barter_in_hand
description: Trading is replaced by barter, which needs a plank selected.
world: trading
actions: [barter]
rules:
  add:
    - name: barter_rubber                               # the old deal, a plank shown in hand
      action: barter
      when: {facing: trader, selected: plank}
      do: {inventory: {plank: -2, rubber: 1}}
  remove: [trade_rubber]
ground_truth:
  new_actions: [barter]
  added_rules: [barter_rubber]
  removed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [select plank, barter]
  notes: >-
    trade never has an effect ("no rule applies"); barter facing the trader does nothing
    with nothing selected, and with a plank selected takes 2 planks for 1 rubber (the
    plank stays selected while planks are left).
