# A new required action: kneading no longer works; dough is made by the new action `fold`,
# from the same 2 flour and 1 water. The bakery plan fails at `knead`.
name: fold_dough
description: Dough is made by a new action, fold, instead of knead.
world: bakery
actions: [fold]
rules:
  add:
    - name: fold_dough
      action: fold
      do: {inventory: {flour: -2, water: -1, dough: 1}}
  remove: [knead_dough]
ground_truth:
  new_actions: [fold]
  added_rules: [fold_dough]
  removed_rules: [knead_dough]
  expected_failure: knead
  failure_kind: precondition
  solution: [fold]
  notes: knead never has an effect; fold turns 2 flour and 1 water into 1 dough, anywhere.
