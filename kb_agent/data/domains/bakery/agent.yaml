# What the agent side knows about this domain beyond its PDDL: how many placeholder slots
# to reserve for novelties, and how each operator is carried out by env actions.
# The world never reads this file.
placeholders:
  entities: 8
  actions: 8
  goals: 8
executors:
  approach: ["approach {to}"]
  harvest: ["harvest"]
  grind: ["grind"]
  draw_water: ["draw_water"]
  knead: ["knead"]
  bake: ["bake"]
