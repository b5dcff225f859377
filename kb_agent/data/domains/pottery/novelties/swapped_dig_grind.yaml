# Actions remapped: `dig` now grinds glaze from the feldspar in front and `grind` digs clay
# from the clay pit in front (same conditions, same effects, each rule moved to the other
# action). The pottery plan fails at its first `dig`.
name: swapped_dig_grind
description: dig grinds glaze from feldspar, grind digs clay from the clay pit.
world: pottery
rules:
  change:
    dig_clay: {action: grind}
    grind_feldspar: {action: dig}
ground_truth:
  changed_rules: [dig_clay, grind_feldspar]
  expected_failure: dig
  failure_kind: precondition
  solution: [grind]
  notes: >-
    dig facing the clay pit does nothing ("nothing to dig": dig's rule is about feldspar);
    grind there gives the lump, and later dig facing feldspar gives the glaze.
