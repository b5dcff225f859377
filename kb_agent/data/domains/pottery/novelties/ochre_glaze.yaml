# A new ingredient from a new source: the glaze needs colour, 1 ochre per dip; 2 ochre rocks
# lie in the world and `grind` facing one gives 1 ochre (the rock stays). The pottery plan
# fails at `dip`.
name: ochre_glaze
description: Dipping also takes 1 ochre, ground from ochre rocks.
world: pottery
entities:
  ochre_rock: {count: 2, glyph: "o", color: [200, 120, 40]}
items: [ochre]
rules:
  add:
    - name: grind_ochre
      action: grind
      when: {facing: ochre_rock}
      do: {inventory: {ochre: 1}}
  change:
    dip_pot:
      do: {inventory: {fired_pot: -1, glaze: -1, ochre: -1, glazed_pot: 1}}
ground_truth:
  new_entities: [ochre_rock]
  new_items: [ochre]
  added_rules: [grind_ochre]
  changed_rules: [dip_pot]
  expected_failure: dip
  failure_kind: precondition
  solution: [approach ochre_rock, grind, dip]
  # dip with its true requirement and effects
  learned_operator:
    preconditions: ["(>= (inventory fired_pot) 1)", "(>= (inventory glaze) 1)", "(>= (inventory ochre) 1)"]
    effects: ["(decrease (inventory fired_pot) 1)", "(decrease (inventory glaze) 1)",
              "(decrease (inventory ochre) 1)", "(increase (inventory glazed_pot) 1)"]
  notes: dip with a fired pot and glaze but no ochre does nothing ("no rule applies"); grind works as before on feldspar.
