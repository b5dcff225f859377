# A new intermediate item behind a deep setup: the pot is dipped in a glaze slurry, no
# longer in dry glaze. The slurry is mixed at a new cistern, with 1 glaze and 1 lump of clay
# carried and a bowl selected to mix in (the bowl stays); the bowl is thrown on the wheel from
# 1 lump of clay by the new action `throw_bowl`. The pottery plan fails at `dip`, with the
# glaze and no clay left: two digs, the bowl, its selection and the mixing come first.
name: glaze_slurry
description: Pots are dipped in a slurry mixed at a cistern from glaze and clay, in a bowl thrown on the wheel.
world: pottery
entities:
  cistern: {count: 1, glyph: "O", color: [60, 120, 200]}
items: [slurry, bowl]
actions: [throw_bowl, mix]
rules:
  add:
    - name: throw_bowl
      action: throw_bowl
      when: {facing: wheel}
      do: {inventory: {clay: -1, bowl: 1}}
    - name: mix_slurry
      action: mix
      when: {facing: cistern, selected: bowl, at_least: {bowl: 1}}
      do: {inventory: {glaze: -1, clay: -1, slurry: 1}}
  change:
    dip_pot:
      do: {inventory: {fired_pot: -1, slurry: -1, glazed_pot: 1}}
ground_truth:
  new_entities: [cistern]
  new_items: [slurry, bowl]
  new_actions: [throw_bowl, mix]
  added_rules: [throw_bowl, mix_slurry]
  changed_rules: [dip_pot]
  expected_failure: dip
  failure_kind: precondition
  solution: [approach clay_pit, dig, dig, approach wheel, throw_bowl, select bowl,
             approach cistern, mix, dip]
  notes: >-
    dip with a fired pot and glaze does nothing ("no rule applies"). The slurry needs the
    cistern in front, the bowl selected (not the wood the plan holds), and 1 glaze and 1
    lump of clay carried; the bowl itself takes a lump, so two are dug. The glaze the plan
    ground goes into the slurry.
