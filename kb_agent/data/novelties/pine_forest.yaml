# A role moved to a new entity while the old one is gone: no trees grow any more (a new map
# holds none); pines stand in their place, and `break` fells a pine for a tree log and
# `extract_rubber` (tree tap selected) taps a pine for rubber. With no tree on the map no
# plan exists from the start; carried out anyway, the pogostick plan fails at its first
# `approach` (approach tree: none on the map).
name: pine_forest
description: No trees, but 5 pines that break fells for logs and a tree tap taps for rubber.
world: pogostick
entities:
  pine: {count: 5, glyph: "P", color: [20, 90, 60]}
counts: {tree: 0}
rules:
  change:
    break_tree:
      when: {facing: pine}
    extract_rubber:
      when: {facing: pine}
ground_truth:
  new_entities: [pine]
  changed_rules: [break_tree, extract_rubber]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach pine, break]
  notes: >-
    info["world"] shows 0 trees and 5 pines, so the KB's plan needs a tree that is not
    there. Breaking a pine gives 1 log (the pine is felled); extract_rubber facing a pine
    with the tree tap selected gives 1 rubber (the pine stays), so a pine must be left
    standing for the rubber, as trees were. The rules keep their names (break_tree,
    extract_rubber) but now face pines.
