# A new precondition over symbols the KB already has (an entity faced): craft_stick works
# only facing the crafting table (the KB has it need nothing but 2 planks). The plan crafts
# sticks right after its last craft_plank, facing free space: the pogostick plan fails at
# its first `craft_stick`.
name: sticks_at_table
description: Crafting sticks needs the crafting table in front.
world: pogostick
rules:
  change:
    craft_stick:
      when: {facing: crafting_table}
ground_truth:
  changed_rules: [craft_stick]
  expected_failure: craft_stick
  failure_kind: precondition
  solution: [approach crafting_table, craft_stick]
  # the solution as one operator standing in for craft_stick
  learned_operator:
    preconditions: ["(>= (inventory plank) 2)"]
    effects: ["(decrease (inventory plank) 2)", "(increase (inventory stick) 4)"]
    side_effects: ["(facing crafting_table)", "(not (facing air))", "(not (facing tree))"]
  notes: >-
    craft_stick facing anything but the crafting table does nothing ("nothing to
    craft_stick"); at the table it works as before. After the solution the agent already
    faces the table, so the plan's next craft_stick works and its approach of the table has
    nothing to do ("already facing").
