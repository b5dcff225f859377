# An entity state with a capacity: every lump dug leaves the clay pit `dry`, and nothing is
# dug from a dry pit. Soaking it (`soak`, facing the dry pit) takes 3 units of water at once;
# a spring gives 1 unit per `draw_water`, and the hands carry only 1 unless the agent has the
# jar lying half buried in the world (`dig` facing it digs it up), then up to 3. The pottery
# plan fails at its second `dig`.
name: dry_pit
description: Digging dries the clay pit; soak it with 3 units of water, carried from a spring in a jar.
world: pottery
entities:
  spring: {count: 1, glyph: "s", color: [70, 160, 230]}
  jar: {count: 1, glyph: "j", color: [200, 140, 100]}
items: [water, jar]
actions: [draw_water, soak]
states: [dry]
rules:
  add:
    - name: dig_up_jar
      action: dig
      when: {facing: jar}
      do: {faced: air, inventory: {jar: 1}}
    - name: draw_water_in_jar
      action: draw_water
      when: {facing: spring, at_least: {jar: 1}, less_than: {water: 3}}
      do: {inventory: {water: 1}}
    - name: draw_water
      action: draw_water
      when: {facing: spring, less_than: {water: 1}}
      do: {inventory: {water: 1}}
    - name: soak_pit
      action: soak
      when: {facing: clay_pit, faced_has: [dry]}
      do: {inventory: {water: -3}, remove_faced_states: [dry]}
  change:
    dig_clay:
      when: {faced_lacks: [dry]}
      do: {add_faced_states: [dry]}
ground_truth:
  new_entities: [spring, jar]
  new_items: [water, jar]
  new_actions: [draw_water, soak]
  new_states: [dry]
  added_rules: [dig_up_jar, draw_water_in_jar, draw_water, soak_pit]
  changed_rules: [dig_clay]
  expected_failure: dig
  failure_kind: precondition
  solution: [approach jar, dig, approach spring, draw_water, draw_water, draw_water,
             approach clay_pit, soak, dig]
  notes: >-
    After the first dig the clay pit is dry (info states), so the second dig does nothing
    ("no rule applies"). Without the jar only 1 unit of water can be carried, never the 3
    soak needs. The map holds one clay pit, so it is the one soaked; the dig after the soak
    dries it again, which the plan, with its 2 lumps, no longer minds.
