# A role moved to a new entity while the old one is gone: no kiln on a new map; pots are
# fired in an open firing pit instead, fed with wood from the hand as the kiln was. With no
# kiln no plan exists from the start; carried out anyway, the pottery plan fails at
# `approach` (approach kiln: none on the map).
name: pit_firing
description: No kiln; pots are fired in a firing pit, fed with the wood held.
world: pottery
entities:
  firing_pit: {count: 1, glyph: "P", color: [110, 60, 40]}
counts: {kiln: 0}
rules:
  change:
    fire_pot:
      when: {facing: firing_pit}
ground_truth:
  new_entities: [firing_pit]
  changed_rules: [fire_pot]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach firing_pit, fire]
  notes: >-
    info["world"] shows 0 kilns and 1 firing pit. The plan digs, shapes and grinds as
    before, then cannot approach a kiln; facing the firing pit with the wood still selected,
    fire works as it did at the kiln.
