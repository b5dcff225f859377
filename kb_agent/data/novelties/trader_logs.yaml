# A source replaced, with a new action and an entity state (NovelGym's mi_h): trees can no
# longer be felled (break_tree is gone, so no logs and no saplings from them); instead the
# new action `interact` facing the trader greets it the first time (the trader is then
# `greeted`) and hands over 2 tree logs the second (the greeting is used up). The trading
# plan fails at its first `break`.
name: trader_logs
description: Trees cannot be felled; every second interaction with the trader gives 2 logs.
world: trading
actions: [interact]
states: [greeted]
rules:
  add:
    - name: greet_trader
      action: interact
      when: {facing: trader, faced_lacks: [greeted]}
      do: {add_faced_states: [greeted]}
    - name: trader_gives_logs
      action: interact
      when: {facing: trader, faced_has: [greeted]}
      do: {remove_faced_states: [greeted], inventory: {tree_log: 2}}
  remove: [break_tree]
ground_truth:
  new_actions: [interact]
  new_states: [greeted]
  added_rules: [greet_trader, trader_gives_logs]
  removed_rules: [break_tree]
  expected_failure: break
  failure_kind: precondition
  solution: [approach trader, interact, interact]
  notes: >-
    break has no rule left, so facing a tree it does nothing ("no rule applies"). The first
    interact shows the state greeted on the trader in info["states"] and gives nothing; the
    second gives 2 logs and clears it. 2 logs make the 8 planks the task needs (2 for the
    rubber, 2 for the sticks, 2 for the pogo stick), so one pair of interactions suffices.
