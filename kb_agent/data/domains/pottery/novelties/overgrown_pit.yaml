# An obstacle: brambles grow on every free cell beside the clay pit, so it cannot be
# approached until one is cut away (`chop` facing a bramble removes it, no wood). The
# pottery plan fails at its first `approach` (approach clay_pit: no path).
name: overgrown_pit
description: Brambles ring the clay pit; chop one away to reach it.
world: pottery
entities:
  bramble: {near: clay_pit, glyph: "%", color: [90, 110, 40]}
rules:
  add:
    - name: chop_bramble
      action: chop
      when: {facing: bramble}
      do: {faced: air}
ground_truth:
  new_entities: [bramble]
  added_rules: [chop_bramble]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach bramble, chop, approach clay_pit]
  notes: >-
    approach clay_pit finds no path; chopping the nearest bramble frees a cell beside the
    pit. Brambles may also wall in a tree, the wheel, the kiln or a feldspar standing
    beside the pit; another tree or feldspar does as well, the wheel or the kiln needs a
    second bramble cut.
