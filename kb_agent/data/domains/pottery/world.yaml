# What the simulator does in the pottery domain (the agent never reads this file).
# Format: domains/README.md. The agent's model of it is domain.pddl.
# A glazed pot: clay dug at a clay pit (a few lumps at a time), thrown on the wheel, fired in
# a kiln fed by hand with wood, dipped in a glaze ground from feldspar.
name: pottery
description: Make a glazed pot from clay, a potter's wheel, a wood-fired kiln and feldspar glaze.
map: {width: 12, height: 12, free: air, border: wall}
max_steps: 300

# Entity types that stand on the map, in id order (the LiDAR column order).
entities:
  air:      {glyph: ".", color: [245, 245, 240]}
  wall:     {glyph: "#", color: [90, 90, 90], approachable: false}
  clay_pit: {count: 1, glyph: "c", color: [176, 110, 70]}
  tree:     {count: 3, glyph: "T", color: [34, 139, 34]}
  wheel:    {count: 1, glyph: "W", color: [120, 120, 130]}
  kiln:     {count: 1, glyph: "K", color: [190, 70, 40]}
  feldspar: {count: 2, glyph: "f", color: [235, 205, 190]}

items: [clay, wood, pot, fired_pot, glaze, glazed_pot]
actions: [dig, chop, shape, fire, grind, dip]
states: []

# A new episode: random free cell and heading, facing free space, empty inventory.
start: {facing: air}

goal:
  inventory: {glazed_pot: 1}

# The first rule of an action whose `when` holds fires; a negative inventory change is
# also a requirement (the items must be there).
rules:
  # a lump of clay from the pit, which stays; the hands carry at most 3 lumps
  - name: dig_clay
    action: dig
    when: {facing: clay_pit, less_than: {clay: 3}}
    do: {inventory: {clay: 1}}

  # felling a tree gives 2 wood; the cell becomes free
  - name: chop_tree
    action: chop
    when: {facing: tree}
    do: {faced: air, inventory: {wood: 2}}

  # throwing a pot on the wheel takes 2 lumps of clay
  - name: shape_pot
    action: shape
    when: {facing: wheel}
    do: {inventory: {clay: -2, pot: 1}}

  # the kiln is fed from the hand: wood selected, one piece burnt per firing
  - name: fire_pot
    action: fire
    when: {facing: kiln, selected: wood}
    do: {inventory: {wood: -1, pot: -1, fired_pot: 1}}

  # glaze ground from the feldspar in front, which stays
  - name: grind_feldspar
    action: grind
    when: {facing: feldspar}
    do: {inventory: {glaze: 1}}

  # dipping a fired pot in glaze, anywhere
  - name: dip_pot
    action: dip
    do: {inventory: {fired_pot: -1, glaze: -1, glazed_pot: 1}}
