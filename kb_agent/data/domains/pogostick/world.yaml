# What the simulator does in the pogostick domain (the agent never reads this file).
# Format: domains/README.md. The agent's model of it is domain.pddl.
name: pogostick
description: Craft a pogo stick from trees and a crafting table (after NovelGridworlds).
map: {width: 12, height: 12, free: air, border: wall}
max_steps: 300

# Entity types that stand on the map, in id order (the LiDAR column order).
entities:
  air:            {glyph: ".", color: [245, 245, 240]}
  wall:           {glyph: "#", color: [90, 90, 90], approachable: false}
  tree:           {count: 5, glyph: "T", color: [34, 139, 34]}
  crafting_table: {count: 1, glyph: "C", color: [160, 82, 45]}

items: [tree_log, plank, stick, tree_tap, rubber, pogo_stick]
actions: [break, extract_rubber, craft_plank, craft_stick, craft_tree_tap, craft_pogo_stick]
states: []

# A new episode: random free cell and heading, facing free space, empty inventory.
start: {facing: air}

goal:
  inventory: {pogo_stick: 1}

# The first rule of an action whose `when` holds fires; a negative inventory change is
# also a requirement (the items must be there).
rules:
  - name: break_tree
    action: break
    when: {facing: tree}
    do: {faced: air, inventory: {tree_log: 1}}

  - name: extract_rubber
    action: extract_rubber
    when: {facing: tree, selected: tree_tap}
    do: {inventory: {rubber: 1}}

  - name: craft_plank
    action: craft_plank
    do: {inventory: {tree_log: -1, plank: 4}}

  - name: craft_stick
    action: craft_stick
    do: {inventory: {plank: -2, stick: 4}}

  - name: craft_tree_tap
    action: craft_tree_tap
    when: {facing: crafting_table}
    do: {inventory: {plank: -4, stick: -1, tree_tap: 1}}

  - name: craft_pogo_stick
    action: craft_pogo_stick
    when: {facing: crafting_table}
    do: {inventory: {stick: -4, plank: -2, rubber: -1, pogo_stick: 1}}
