# An entity state on the trader, cleared with more than can be carried bare-handed, and a
# container that must be made: every felled tree offends the trader (state `offended`), who
# will not trade while offended; `gift` facing him takes 3 berries at once and clears it. A
# berry bush lies in the world; `pick` facing it gives 1 berry, carrying at most 1, or up to
# 3 with a basket, which lies nowhere: the new action `weave` at the crafting table makes
# one from 2 sticks. The trading plan fails at `trade`, after its first felled tree.
name: offended_trader
description: Felling a tree offends the trader; a gift of 3 berries, carried in a woven basket, appeases him.
world: trading
entities:
  berry_bush: {count: 1, glyph: "b", color: [150, 30, 90]}
items: [berry, basket]
actions: [pick, gift, weave]
states: [offended]
rules:
  add:
    - name: weave_basket                                # a basket from 2 sticks, at the table
      action: weave
      when: {facing: crafting_table}
      do: {inventory: {stick: -2, basket: 1}}
    - name: pick_into_basket                            # with a basket, up to 3 berries
      action: pick
      when: {facing: berry_bush, at_least: {basket: 1}, less_than: {berry: 3}}
      do: {inventory: {berry: 1}}
    - name: pick_berry                                  # bare-handed, one
      action: pick
      when: {facing: berry_bush, less_than: {berry: 1}}
      do: {inventory: {berry: 1}}
    - name: gift_berries                                # 3 berries at once appease him
      action: gift
      when: {facing: trader, faced_has: [offended]}
      do: {inventory: {berry: -3}, remove_faced_states: [offended]}
  change:
    break_tree:                                         # each felled tree offends the trader
      do: {add_states: {trader: [offended]}}
    trade_rubber:                                       # no deal while offended
      when: {faced_lacks: [offended]}
ground_truth:
  new_entities: [berry_bush]
  new_items: [berry, basket]
  new_actions: [pick, gift, weave]
  new_states: [offended]
  added_rules: [weave_basket, pick_into_basket, pick_berry, gift_berries]
  changed_rules: [break_tree, trade_rubber]
  expected_failure: trade
  failure_kind: precondition
  solution: [craft_stick, approach crafting_table, weave, approach berry_bush, pick, pick, pick,
             approach trader, gift, trade]
  notes: >-
    After the first break of a tree the trader is offended (info states), so trade does
    nothing ("no rule applies"). Without a basket only 1 berry can be carried, never the 3
    gift needs; no basket is on the map or in the world counts, and weave needs 2 sticks
    at the table. From the failure state (4 planks) craft_stick leaves the 2 planks the
    trade takes. Every felled tree offends him again: the plan fells its second tree after
    trading, so one gift does, but a tree felled between the gift and a trade needs another.
