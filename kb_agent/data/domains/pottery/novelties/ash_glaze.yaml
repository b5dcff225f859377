# A source replaced: the feldspar here gives no glaze (`grind` has no rule left); glaze is
# raked as ash from the kiln's firebox by the new action `rake` (the kiln stays as it was).
# The pottery plan fails at `grind`.
name: ash_glaze
description: Feldspar gives no glaze; the new action rake takes ash glaze from the kiln.
world: pottery
actions: [rake]
rules:
  add:
    - name: rake_ash
      action: rake
      when: {facing: kiln}
      do: {inventory: {glaze: 1}}
  remove: [grind_feldspar]
ground_truth:
  new_actions: [rake]
  added_rules: [rake_ash]
  removed_rules: [grind_feldspar]
  expected_failure: grind
  failure_kind: precondition
  solution: [approach kiln, rake]
  notes: >-
    grind facing feldspar does nothing ("no rule applies"); the feldspar stays on the map.
    rake needs nothing selected or fired first; the plan's next stop is the kiln anyway.
