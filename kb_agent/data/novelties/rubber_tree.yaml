# A new resource source: ordinary trees give no rubber any more; rubber trees do.
name: rubber_tree
description: Rubber comes only from rubber trees, a new entity.
world: pogostick
entities:
  rubber_tree: {count: 2, glyph: "R", color: [110, 70, 30]}
rules:
  change:
    extract_rubber:
      when: {facing: rubber_tree}
ground_truth:
  new_entities: [rubber_tree]
  changed_rules: [extract_rubber]
  expected_failure: extract_rubber
  failure_kind: precondition
  solution: [approach rubber_tree, extract_rubber]
  notes: extract_rubber facing an ordinary tree does nothing; facing a rubber tree it works.
