# An entity that moves (NovelGym's moving_traders): the trader walks at random, after every
# env step taking one step to a free neighbouring cell or staying, each as likely. It is
# often gone by the step after `approach trader`, so the trading plan fails at `trade`
# (the monitor sees the approach's effect, facing the trader, missing first).
name: wandering_trader
description: The trader walks at random.
world: trading
entity_changes:
  trader: {moves: random_walk}
ground_truth:
  changed_entities: [trader]
  expected_failure: trade
  failure_kind: missing_effect
  solution: [approach trader, trade]
  notes: >-
    The trader stays put for a step only with probability 1 / (free neighbours + 1), so
    approach and trade work together only now and then: the solution, repeated, recovers
    trade (on the same seed the same draws). The plan succeeds where the trader happened
    to stay; a trader in a path may also leave another approach with no path for a step.
