# A new required action: crafting planks from a log no longer works; logs must be scraped.
name: scrape_planks
description: Planks are made by a new action, scrape, instead of craft_plank.
world: pogostick
actions: [scrape]
rules:
  add:
    - name: scrape_log
      action: scrape
      do: {inventory: {tree_log: -1, plank: 4}}
  remove: [craft_plank]
ground_truth:
  new_actions: [scrape]
  added_rules: [scrape_log]
  removed_rules: [craft_plank]
  expected_failure: craft_plank
  failure_kind: precondition
  solution: [scrape]
  notes: craft_plank never has an effect; scrape turns 1 log into 4 planks.
