# A source removed, a new entity and a new action supplying the same resource: trees give
# no rubber any more (extract_rubber does nothing anywhere); a sap well lies in the world
# and the new action `draw_sap` facing it gives 1 rubber (the well stays). The pogostick
# plan fails at `extract_rubber`.
name: sap_well
description: Trees give no rubber; the new action draw_sap draws it from a sap well.
world: pogostick
entities:
  sap_well: {count: 1, glyph: "s", color: [170, 120, 40]}
actions: [draw_sap]
rules:
  add:
    - name: draw_sap
      action: draw_sap
      when: {facing: sap_well}
      do: {inventory: {rubber: 1}}
  remove: [extract_rubber]
ground_truth:
  new_entities: [sap_well]
  new_actions: [draw_sap]
  added_rules: [draw_sap]
  removed_rules: [extract_rubber]
  expected_failure: extract_rubber
  failure_kind: precondition
  solution: [approach sap_well, draw_sap]
  notes: >-
    extract_rubber has no rule left, so it never has an effect ("no rule applies");
    draw_sap needs nothing selected (the tree tap the plan crafts is of no use any more).
