# Stacks on dynamite: the blast also sets the crafting table on fire, and nothing can be
# crafted at a burning table. A water tap gives 1 unit of water per use; the agent carries
# only 1 unless it holds a bowl (a concave container lying in the world), then up to 5.
# Putting the fire out takes 5 units at once.
name: fire
description: Blasting sets the crafting table on fire; put it out with 5 units of water.
world: pogostick
requires: [dynamite]
entities:
  water_tap: {count: 1, glyph: "w", color: [40, 120, 220]}
  bowl: {count: 1, glyph: "u", color: [230, 200, 120]}
items: [water, bowl]
actions: [collect_water, extinguish]
states: [on_fire]
rules:
  add:
    - name: collect_bowl
      action: break
      when: {facing: bowl}
      do: {faced: air, inventory: {bowl: 1}}
    - name: collect_water_in_bowl
      action: collect_water
      when: {facing: water_tap, at_least: {bowl: 1}, less_than: {water: 5}}
      do: {inventory: {water: 1}}
    - name: collect_water
      action: collect_water
      when: {facing: water_tap, less_than: {water: 1}}
      do: {inventory: {water: 1}}
    - name: extinguish_fire
      action: extinguish
      when: {facing: crafting_table, faced_has: [on_fire]}
      do: {inventory: {water: -5}, remove_faced_states: [on_fire]}
  change:
    blast_ore:
      do: {add_states: {crafting_table: [on_fire]}}
    craft_tree_tap:
      when: {faced_lacks: [on_fire]}
    craft_pogo_stick:
      when: {faced_lacks: [on_fire]}
ground_truth:
  new_entities: [water_tap, bowl]
  new_items: [water, bowl]
  new_actions: [collect_water, extinguish]
  new_states: [on_fire]
  added_rules: [collect_bowl, collect_water_in_bowl, collect_water, extinguish_fire]
  changed_rules: [blast_ore, craft_tree_tap, craft_pogo_stick]
  expected_failure: craft_pogo_stick
  failure_kind: precondition
  solution: [approach bowl, break, approach water_tap, collect_water, collect_water,
             collect_water, collect_water, collect_water, approach crafting_table,
             extinguish, craft_pogo_stick]
  notes: >-
    After a blast the table is on fire (info states), so craft_pogo_stick does nothing;
    the original plan, which never blasts, fails there already for lack of iron.
