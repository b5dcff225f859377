# A new resource source: the well has run dry (it stands, but draw_water facing it does
# nothing); a spring gives water instead, the bucket holding 2 as before. The bakery plan
# fails at its first step's action, `draw_water`.
name: dry_well
description: The well is dry; water is drawn from a spring, a new entity.
world: bakery
entities:
  spring: {count: 1, glyph: "~", color: [90, 170, 230]}
rules:
  change:
    draw_water:
      when: {facing: spring}
ground_truth:
  new_entities: [spring]
  changed_rules: [draw_water]
  expected_failure: draw_water
  failure_kind: precondition
  solution: [approach spring, draw_water]
  notes: >-
    draw_water facing the well does nothing ("nothing to draw_water"); facing the spring it
    works, up to 2 units carried.
