# An obstacle: brambles grow on every free cell beside a wheat, so no wheat can be approached
# until a bramble is cut (harvest facing one clears it, giving nothing). The bakery plan
# fails at an `approach`: the wheat's (no path), or the well's where brambles wall it in too.
name: brambles
description: Brambles surround the wheat; harvest one to reach a wheat.
world: bakery
entities:
  bramble: {near: wheat, glyph: "x", color: [110, 80, 50]}
rules:
  add:
    - name: cut_bramble
      action: harvest
      when: {facing: bramble}
      do: {faced: air}
ground_truth:
  new_entities: [bramble]
  added_rules: [cut_bramble]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach bramble, harvest, approach wheat]
  notes: >-
    approach wheat finds no path; cutting the bramble in front of a wheat opens one, and
    every other wheat needs a bramble of its own cut. Where a wheat stands beside the well,
    the mill or the oven, brambles may wall that in too: on 5 of seeds 0-39 the well is
    walled in and the plan fails at its first approach, the well's. The solution then still
    reaches a wheat, and the well needs a bramble beside it cut.
