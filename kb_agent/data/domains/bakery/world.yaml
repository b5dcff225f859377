# What the simulator does in the bakery domain (the agent never reads this file).
# Format: domains/README.md. The agent's model of it is domain.pddl.
name: bakery
description: Bake a loaf of bread from wheat, a mill, a well and an oven.
map: {width: 12, height: 12, free: air, border: wall}
max_steps: 200

entities:
  air:   {glyph: ".", color: [245, 245, 240]}
  wall:  {glyph: "#", color: [90, 90, 90], approachable: false}
  wheat: {count: 6, glyph: "w", color: [230, 200, 60]}
  mill:  {count: 1, glyph: "M", color: [150, 150, 170]}
  well:  {count: 1, glyph: "O", color: [40, 120, 220]}
  oven:  {count: 1, glyph: "V", color: [180, 60, 30]}

items: [grain, flour, water, dough, bread]
actions: [harvest, grind, draw_water, knead, bake]
start: {facing: air}

goal:
  inventory: {bread: 1}

rules:
  - name: harvest_wheat
    action: harvest
    when: {facing: wheat}
    do: {faced: air, inventory: {grain: 2}}

  - name: grind_grain
    action: grind
    when: {facing: mill}
    do: {inventory: {grain: -2, flour: 1}}

  - name: draw_water          # a bucket holds at most 2 units
    action: draw_water
    when: {facing: well, less_than: {water: 2}}
    do: {inventory: {water: 1}}

  - name: knead_dough
    action: knead
    do: {inventory: {flour: -2, water: -1, dough: 1}}

  - name: bake_bread
    action: bake
    when: {facing: oven}
    do: {inventory: {dough: -1, bread: 1}}
