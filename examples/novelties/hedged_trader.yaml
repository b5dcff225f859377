# A held-out variant (not shipped, not in the suite): an obstacle round the trader in the trading
# world, cleared only with a plank selected (the shipped ones: fences, brambles, thorns with a
# stick). Run it with kb-agent run trading --novelty examples/novelties/hedged_trader.yaml
name: hedged_trader
description: Hedges grow round the trader; break cuts one with a plank selected.
world: trading
entities:
  hedge: {near: trader, glyph: "h", color: [40, 140, 40]}
rules:
  add:
    - name: cut_hedge
      action: break
      when: {facing: hedge, selected: plank}
      do: {faced: air}
ground_truth:
  new_entities: [hedge]
  added_rules: [cut_hedge]
  expected_failure: approach
  failure_kind: precondition
  solution: [select plank, approach hedge, break, approach trader]
  notes: held-out obstacle variant in another world, with another item selected to clear.
