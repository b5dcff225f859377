# A new precondition with a new item that lies nowhere: the tree tap is cut only with a saw
# selected, and the saw is made by a new action at the crafting table, `craft_saw`, from 2
# planks and 1 stick (tree -> log -> planks -> sticks -> saw). The plan never makes one: the
# pogostick plan fails at `craft_tree_tap`.
name: saw_for_tap
description: Crafting the tree tap needs a saw selected; the new action craft_saw makes one at the table.
world: pogostick
items: [saw]
actions: [craft_saw]
rules:
  add:
    - name: craft_saw                                   # a saw from known items, at the table
      action: craft_saw
      when: {facing: crafting_table}
      do: {inventory: {plank: -2, stick: -1, saw: 1}}
  change:
    craft_tree_tap:                                     # the table in front, and the saw in hand
      when: {selected: saw}
ground_truth:
  new_items: [saw]
  new_actions: [craft_saw]
  added_rules: [craft_saw]
  changed_rules: [craft_tree_tap]
  expected_failure: craft_tree_tap
  failure_kind: precondition
  solution: [craft_saw, select saw, craft_tree_tap]
  # the solution as one operator standing in for craft_tree_tap
  learned_operator:
    preconditions: ["(facing crafting_table)", "(>= (inventory plank) 6)", "(>= (inventory stick) 2)"]
    effects: ["(decrease (inventory plank) 6)", "(decrease (inventory stick) 2)",
              "(increase (inventory tree_tap) 1)"]
    # the saw is made, kept and selected
    side_effects: ["(increase (inventory saw) 1)", "(holding saw)", "(not (holding air))",
                   "(not (holding tree_log))", "(not (holding plank))", "(not (holding stick))",
                   "(not (holding tree_tap))", "(not (holding rubber))"]
  notes: >-
    At the table with 8 planks and 8 sticks craft_tree_tap does nothing with nothing
    selected ("no rule applies"); no saw is on the map or in the world counts. craft_saw
    works only facing the crafting table and the saw is never used up, so one saw serves
    every tap. After the solution 2 planks and 6 sticks are left, what the pogo stick needs.
