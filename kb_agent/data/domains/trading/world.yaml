# What the simulator does in the trading domain (the agent never reads this file).
# Format: domains/README.md. The agent's model of it is domain.pddl.
# A pogo stick again, but the rubber comes from a trader, not from a tree tap, and a felled
# tree leaves a sapling that can be planted to grow a new one (after the Polycraft pogo-stick
# task of NovelGym, which novelties/README.md's second table perturbs).
name: trading
description: Craft a pogo stick from trees, a crafting table and a trader who swaps planks for rubber.
map: {width: 12, height: 12, free: air, border: wall}
max_steps: 300

# Entity types that stand on the map, in id order (the LiDAR column order).
entities:
  air:            {glyph: ".", color: [245, 245, 240]}
  wall:           {glyph: "#", color: [90, 90, 90], approachable: false}
  tree:           {count: 4, glyph: "T", color: [34, 139, 34]}
  crafting_table: {count: 1, glyph: "C", color: [160, 82, 45]}
  trader:         {count: 1, glyph: "$", color: [200, 60, 200]}

items: [tree_log, sapling, plank, stick, rubber, pogo_stick]
actions: [break, place_sapling, craft_plank, craft_stick, trade, craft_pogo_stick]
states: []

# A new episode: random free cell and heading, facing free space, empty inventory.
start: {facing: air}

goal:
  inventory: {pogo_stick: 1}

# The first rule of an action whose `when` holds fires; a negative inventory change is
# also a requirement (the items must be there).
rules:
  # felling a tree gives a log and a sapling; the cell becomes free
  - name: break_tree
    action: break
    when: {facing: tree}
    do: {faced: air, inventory: {tree_log: 1, sapling: 1}}

  # planting: the sapling from the inventory grows into a tree on the free cell in front
  - name: place_sapling
    action: place_sapling
    when: {facing: air, at_least: {sapling: 1}}
    do: {faced: tree, inventory: {sapling: -1}}

  - name: craft_plank
    action: craft_plank
    do: {inventory: {tree_log: -1, plank: 4}}

  - name: craft_stick
    action: craft_stick
    do: {inventory: {plank: -2, stick: 4}}

  # the trader, faced, takes 2 planks for 1 rubber
  - name: trade_rubber
    action: trade
    when: {facing: trader}
    do: {inventory: {plank: -2, rubber: 1}}

  - name: craft_pogo_stick
    action: craft_pogo_stick
    when: {facing: crafting_table}
    do: {inventory: {stick: -4, plank: -2, rubber: -1, pogo_stick: 1}}
