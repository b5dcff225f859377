# A role moved onto an entity already on the map: no crafting table stands on a new map, and
# the trader, who still trades, is where the pogo stick is put together (craft_pogo_stick
# works only facing the trader). With no table no plan exists from the start; carried out
# anyway, the trading plan fails at its first `approach` of the table (none on the map).
name: trader_assembles
description: No crafting table; the pogo stick is crafted facing the trader.
world: trading
counts: {crafting_table: 0}
rules:
  change:
    craft_pogo_stick:                                   # the trader's counter is the table now
      when: {facing: trader}
ground_truth:
  changed_rules: [craft_pogo_stick]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach trader, craft_plank]
  notes: >-
    info["world"] shows 0 crafting tables and nothing new. The plan fells its first tree,
    then cannot approach a table; craft_plank and craft_stick work anywhere, trade and
    craft_pogo_stick facing the trader, so the plan's steps at the table are done there.
