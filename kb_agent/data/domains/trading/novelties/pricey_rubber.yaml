# A higher numeric requirement of 3x: the trader wants 6 planks for a rubber, not 2. The
# trading plan comes to the trader with the 4 planks of its first log: it fails at `trade`.
name: pricey_rubber
description: The trader takes 6 planks for 1 rubber instead of 2.
world: trading
rules:
  change:
    trade_rubber:                                       # 3x the price
      do: {inventory: {plank: -6, rubber: 1}}
ground_truth:
  changed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [approach tree, break, craft_plank, approach trader, trade]
  # trade with its true requirement and effects
  learned_operator:
    preconditions: ["(facing trader)", "(>= (inventory plank) 6)"]
    effects: ["(decrease (inventory plank) 6)", "(increase (inventory rubber) 1)"]
  notes: >-
    With 4 planks trade does nothing ("no rule applies"); a second log first makes 8. The
    plan's own second log then covers the sticks and the pogo stick (3 of the 4 trees
    felled in all).
