# A renamed item: firing now yields bisque, an item new to the KB, where it yielded a fired
# pot, and dipping takes the bisque where it took the fired pot. Nothing the plan does is
# refused: the pottery plan succeeds, with a missing effect at `fire` (no fired pot).
name: bisque
description: Firing yields bisque instead of a fired pot; dipping glazes the bisque.
world: pottery
items: [bisque]
rules:
  change:
    fire_pot:
      do: {inventory: {wood: -1, pot: -1, bisque: 1}}
    dip_pot:
      do: {inventory: {bisque: -1, glaze: -1, glazed_pot: 1}}
ground_truth:
  new_items: [bisque]
  changed_rules: [fire_pot, dip_pot]
  expected_failure: null
  failure_kind: missing_effect
  # fire with its true effect
  learned_operator:
    preconditions: ["(facing kiln)", "(holding wood)", "(>= (inventory pot) 1)"]
    effects: ["(decrease (inventory wood) 1)", "(decrease (inventory pot) 1)",
              "(increase (inventory bisque) 1)"]
  notes: >-
    fire still burns a wood and takes the pot, but gives bisque, not a fired pot (the KB
    predicts a fired pot: missing effect); dip then needs the bisque the plan has, so the
    goal is reached. A plan that fires and expects to dip a fired pot it holds would fail.
