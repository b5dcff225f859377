# An action replaced: `shape` does nothing any more (the wheel's rule is gone; the wheel
# stays on the map); the new action `coil` builds a pot by hand from 2 lumps of clay,
# anywhere. The pottery plan fails at `shape`.
name: coil_pots
description: The wheel no longer shapes; the new action coil builds a pot from 2 clay by hand.
world: pottery
actions: [coil]
rules:
  add:
    - name: coil_pot
      action: coil
      do: {inventory: {clay: -2, pot: 1}}
  remove: [shape_pot]
ground_truth:
  new_actions: [coil]
  added_rules: [coil_pot]
  removed_rules: [shape_pot]
  expected_failure: shape
  failure_kind: precondition
  solution: [coil]
  notes: shape facing the wheel with 2 clay does nothing ("no rule applies"); coil needs no station.
