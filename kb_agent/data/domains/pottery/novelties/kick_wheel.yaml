# Two changes at once, a role moved and a higher requirement: the potter's wheel is gone
# (a new map holds none) and a kick wheel stands instead, where `shape` works; on it a pot
# takes 3 lumps of clay, not 2 (1.5x). The pottery plan fails at `approach` (approach
# wheel: none on the map); facing the kick wheel, shape then fails for a third lump.
name: kick_wheel
description: No potter's wheel; pots are thrown on a kick wheel, 3 lumps of clay each.
world: pottery
entities:
  kick_wheel: {count: 1, glyph: "w", color: [150, 110, 70]}
counts: {wheel: 0}
rules:
  change:
    shape_pot:
      when: {facing: kick_wheel}
      do: {inventory: {clay: -3, pot: 1}}
ground_truth:
  new_entities: [kick_wheel]
  changed_rules: [shape_pot]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach clay_pit, dig, approach kick_wheel, shape]
  # shape with its true place and requirement
  learned_operator:
    preconditions: ["(facing kick_wheel)", "(>= (inventory clay) 3)"]
    effects: ["(decrease (inventory clay) 3)", "(increase (inventory pot) 1)"]
  notes: >-
    info["world"] shows 0 wheels and 1 kick wheel. The plan comes with the 2 lumps it dug;
    shape facing the kick wheel with 2 does nothing ("no rule applies"). A third lump is
    within what the hands carry (at most 3), so one more dig gives it.
