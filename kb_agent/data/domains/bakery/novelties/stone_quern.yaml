# A role moved to a new entity while the old one is gone: no mill on a new map; a stone quern
# stands in its place, and `grind` works only facing it, at its own rate: 3 grain for 1
# flour, not 2. With no mill no plan exists from the start; carried out anyway, the bakery
# plan fails at the `approach` of the mill (none on the map).
name: stone_quern
description: No mill; a stone quern grinds instead, 3 grain to 1 flour.
world: bakery
entities:
  quern: {count: 1, glyph: "Q", color: [120, 115, 105]}
counts: {mill: 0}
rules:
  change:
    grind_grain:
      when: {facing: quern}
      do: {inventory: {grain: -3, flour: 1}}
ground_truth:
  new_entities: [quern]
  changed_rules: [grind_grain]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach wheat, harvest, approach quern, grind]
  notes: >-
    info["world"] shows 0 mills and 1 quern. The plan harvests once (2 grain) and cannot
    approach a mill. Facing the quern grind needs 3 grain, so a second harvest comes first;
    the grind leaves 1 grain, and a third harvest makes 3 for the second flour. The rule
    keeps its name (grind_grain) but faces the quern.
