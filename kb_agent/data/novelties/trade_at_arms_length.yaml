# A new precondition on a known action, a distance (NovelGym's dist_trade): the trader deals
# only with an agent standing exactly 2 steps from it (Manhattan), never beside it, and it
# need not be faced. `approach trader` ends beside the trader, so the trading plan fails at
# `trade`.
name: trade_at_arms_length
description: The trader trades only with an agent 2 steps away, not beside it.
world: trading
rules:
  change:
    trade_rubber:
      when: {within: 2, beyond: 1}
ground_truth:
  changed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [left, left, forward, trade]
  notes: >-
    Beside the trader trade does nothing ("no rule applies"). Every free cell next to the
    agent's is 2 steps from the trader; the solution turns round and steps back into the
    cell behind, which is free on most maps (the path of the approach often came through
    it), and trades there facing away from the trader. Where that cell is taken, any other
    free neighbour does as well.
