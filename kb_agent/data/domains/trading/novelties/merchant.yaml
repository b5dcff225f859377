# A role moved to a new entity while the old one is gone, in the trading world: no trader
# stands on a new map; a merchant does, and `trade` (2 planks for 1 rubber) works only
# facing it. With no trader no plan exists from the start; carried out anyway, the trading
# plan fails at `approach` (approach trader: none on the map).
name: merchant
description: No trader; a merchant swaps 2 planks for 1 rubber instead.
world: trading
entities:
  merchant: {count: 1, glyph: "M", color: [60, 140, 200]}
counts: {trader: 0}
rules:
  change:
    trade_rubber:                                       # the same deal, at the merchant
      when: {facing: merchant}
ground_truth:
  new_entities: [merchant]
  changed_rules: [trade_rubber]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach merchant, trade]
  notes: >-
    info["world"] shows 0 traders and 1 merchant. The plan gets its first log and planks,
    then cannot approach a trader; facing the merchant, trade works as it did at the trader.
