# The pogo stick now needs iron. Iron ore and dynamite lie in the world; blasting the ore
# with dynamite selected gives 4 iron. The pogostick plan fails at `craft_pogo_stick`.
name: dynamite
description: The pogo stick also needs iron, blasted from iron ore with dynamite.
world: pogostick
entities:
  iron_ore: {count: 2, glyph: "o", color: [120, 110, 140]}
  dynamite: {count: 2, glyph: "d", color: [220, 40, 40]}
items: [iron, dynamite]
actions: [blast]
rules:
  add:
    - name: collect_dynamite
      action: break
      when: {facing: dynamite}
      do: {faced: air, inventory: {dynamite: 1}}
    - name: blast_ore
      action: blast
      when: {facing: iron_ore, selected: dynamite}
      do: {faced: air, inventory: {dynamite: -1, iron: 4}}
  change:
    craft_pogo_stick:
      do: {inventory: {stick: -4, plank: -2, rubber: -1, iron: -1, pogo_stick: 1}}
ground_truth:
  new_entities: [iron_ore, dynamite]
  new_items: [iron, dynamite]
  new_actions: [blast]
  added_rules: [collect_dynamite, blast_ore]
  changed_rules: [craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach dynamite, break, select dynamite, approach iron_ore, blast,
             approach crafting_table, craft_pogo_stick]
  notes: craft_pogo_stick needs 1 iron; iron comes only from blasting iron ore.
