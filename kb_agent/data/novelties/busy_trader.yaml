# A known action that fails by chance (NovelGym's busy_traders): the trader is busy half
# the time, and trade then does nothing (the trade rule fires with chance 0.5). The trading
# plan fails at `trade` in about half of the episodes.
name: busy_trader
description: The trader is busy half the time; trade then does nothing.
world: trading
rules:
  change:
    trade_rubber:
      chance: 0.5
ground_truth:
  changed_rules: [trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [trade]
  notes: >-
    Each trade, everything in place, works with probability 0.5 ("no rule applies"
    otherwise, nothing changed): trading again until it works recovers it (on the same seed
    the same draws). The plan succeeds in the other half of the episodes.
