# What the agent side knows about this domain beyond its PDDL: how many placeholder slots
# to reserve for novelties, and how each operator is carried out by env actions.
# The world never reads this file.
placeholders:
  entities: 12  # reserved entity slots: observation inputs for entities a novelty adds
  actions: 24   # reserved action slots: policy outputs for actions a novelty adds (each new
                # entity brings its own `approach` and `select`)
  goals: 8      # reserved goal slots: HER goal inputs for facts about new entity states
# operator -> env action names, in order; {param} is the operator's parameter ?param.
executors:
  approach: ["approach {to}"]
  dig: ["dig"]
  chop: ["chop"]
  shape: ["shape"]
  select: ["select {item}"]
  fire: ["fire"]
  grind: ["grind"]
  dip: ["dip"]
