# Actions remapped on an entity-bound pair: `break` now taps a tree (rubber with the tree tap
# selected, the tree stays) and `extract_rubber` fells it (a log, the cell free). The plan
# breaks its first tree bare-handed: the pogostick plan fails at its first `break`.
name: tapping_fells
description: The actions break and extract_rubber swap what they do to a tree.
world: pogostick
rules:
  change:
    break_tree: {action: extract_rubber}                # extract_rubber fells the tree
    extract_rubber: {action: break}                     # break taps it, tree tap selected
ground_truth:
  changed_rules: [break_tree, extract_rubber]
  expected_failure: break
  failure_kind: precondition
  solution: [extract_rubber]
  notes: >-
    Facing a tree with nothing selected, break does nothing (it needs the tree tap
    selected now); extract_rubber fells the tree for a log. Later, break with the tree tap
    selected gives the rubber and leaves the tree standing, and extract_rubber fells a tree
    whatever is selected.
