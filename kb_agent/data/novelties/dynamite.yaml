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
  learned_operator:
    preconditions: ["(facing crafting_table)"]
    effects: ["(increase (inventory pogo_stick) 1)", "(decrease (inventory stick) 4)",
              "(decrease (inventory plank) 2)", "(decrease (inventory rubber) 1)"]
    # the blast leaves 3 of its 4 iron after crafting, takes one ore and one dynamite, and
    # frees their cells; the dynamite is used up, so nothing stays selected
    side_effects: ["(increase (inventory iron) 3)", "(decrease (world iron_ore) 1)",
                   "(decrease (world dynamite) 1)", "(increase (world air) 2)", "(holding air)",
                   "(not (holding tree_log))", "(not (holding plank))", "(not (holding stick))",
                   "(not (holding tree_tap))", "(not (holding rubber))", "(not (holding axe))"]
  notes: craft_pogo_stick needs 1 iron; iron comes only from blasting iron ore.
