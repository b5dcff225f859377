# An obstacle: fences stand on every free cell beside a tree, so no tree can be
# approached until a fence is broken (break facing a fence removes it).
name: fence
description: Fences surround the trees; break one to reach a tree.
world: pogostick
entities:
  fence: {near: tree, glyph: "+", color: [200, 160, 90]}
rules:
  add:
    - name: break_fence
      action: break
      when: {facing: fence}
      do: {faced: air}
ground_truth:
  new_entities: [fence]
  added_rules: [break_fence]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach fence, break, approach tree]
  notes: >-
    approach tree finds no path; breaking the fence in front of a tree opens one. A fence
    may also wall in the crafting table where it stands beside a tree.
