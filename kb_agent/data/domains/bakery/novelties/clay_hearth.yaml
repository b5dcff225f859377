# A role moved to a new entity while the old one is gone: no oven on a new map; a clay hearth
# stands in its place, and `bake` works only facing it. With no oven no plan exists from the
# start; carried out anyway, the bakery plan fails at the `approach` of the oven (none on the
# map), after everything but the dough and the loaf is made.
name: clay_hearth
description: No oven; bread is baked at a clay hearth.
world: bakery
entities:
  hearth: {count: 1, glyph: "H", color: [200, 110, 70]}
counts: {oven: 0}
rules:
  change:
    bake_bread:
      when: {facing: hearth}
ground_truth:
  new_entities: [hearth]
  changed_rules: [bake_bread]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach hearth, knead, bake]
  notes: >-
    info["world"] shows 0 ovens and 1 hearth. The plan gets its water and 2 flour as before,
    then cannot approach an oven (knead, which needs no station, comes after that approach
    in the plan). Facing the hearth, bake works as it did at the oven.
