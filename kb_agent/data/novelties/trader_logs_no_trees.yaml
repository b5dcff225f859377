# trader_logs on a map without trees (NovelGym's mi_cantplan): no tree grows (a new map
# holds none) and break fells nothing, so the KB has no plan from the start; the logs come
# only from interacting with the trader twice (`interact`, state `greeted`, as in
# trader_logs). Carried out anyway, the trading plan fails at its first `approach`
# (approach tree: none on the map).
name: trader_logs_no_trees
description: No trees; every second interaction with the trader gives 2 logs.
world: trading
counts: {tree: 0}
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
  expected_failure: approach
  failure_kind: precondition
  solution: [approach trader, interact, interact]
  notes: >-
    info["world"] shows 0 trees from the start, so no plan the KB knows gets a log. The
    trader gives 2 logs every second interact (the first sets greeted, the second clears
    it), enough for the whole task.
