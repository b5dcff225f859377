# An obstacle that only a held tool clears: thorns grow on every free cell beside the
# crafting table, and `break` cuts one only with a stick selected (the cut cell becomes free
# space); bare-handed it does nothing. The plan comes for the table with 8 sticks and nothing
# selected: the pogostick plan fails at `approach` (approach crafting_table: no path).
name: thorny_table
description: Thorns surround the crafting table; break cuts one with a stick selected.
world: pogostick
entities:
  thorns: {near: crafting_table, glyph: "%", color: [85, 120, 40]}
rules:
  add:
    - name: cut_thorns                                  # a stick in hand beats the thorns back
      action: break
      when: {facing: thorns, selected: stick}
      do: {faced: air}
ground_truth:
  new_entities: [thorns]
  added_rules: [cut_thorns]
  expected_failure: approach
  failure_kind: precondition
  solution: [select stick, approach thorns, break, approach crafting_table]
  notes: >-
    The thorns are new in the world counts. approach crafting_table finds no path; break
    facing thorns does nothing with nothing (or anything but a stick) selected ("no rule
    applies"), and with a stick selected opens the cell, beside the table, after which the
    approach finds its path. The stick is not used up. Where a tree the plan fells stood
    beside the table, its cell opens a way through the ring and nothing fails.
