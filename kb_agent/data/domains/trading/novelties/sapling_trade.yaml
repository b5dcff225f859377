# A beneficial shortcut with nothing new on the map: the trader takes a sapling for a rubber
# (a rule tried before the old deal, so with a sapling at hand the planks are kept). The
# trading plan trades with its first tree's sapling in the inventory: it still reaches the
# goal, 2 planks better off, with an unexpected effect at `trade`.
name: sapling_trade
description: The trader also takes 1 sapling for 1 rubber, and prefers it to planks.
world: trading
rules:
  add:
    - name: trade_sapling                               # a sapling for a rubber, before the planks
      action: trade
      when: {facing: trader}
      do: {inventory: {sapling: -1, rubber: 1}}
ground_truth:
  added_rules: [trade_sapling]
  expected_failure: null
  failure_kind: unexpected_effect
  solution: [approach trader, trade]
  notes: >-
    Nothing fails. At the trader with a sapling the trade takes the sapling and leaves the
    planks (an unexpected effect: 4 planks kept, the sapling gone); without one it takes 2
    planks as before. The plan ends with 4 planks left over instead of 2, and a sapling
    less to plant.
