# A new precondition of known symbols: a pot is dipped only while turning on the wheel, so
# `dip` needs the wheel in front. The pottery plan dips at the kiln, and fails at `dip`.
name: banding_wheel
description: Dipping a pot in glaze needs the wheel in front.
world: pottery
rules:
  change:
    dip_pot:
      when: {facing: wheel}
ground_truth:
  changed_rules: [dip_pot]
  expected_failure: dip
  failure_kind: precondition
  solution: [approach wheel, dip]
  # dip with its true precondition
  learned_operator:
    preconditions: ["(facing wheel)", "(>= (inventory fired_pot) 1)", "(>= (inventory glaze) 1)"]
    effects: ["(decrease (inventory fired_pot) 1)", "(decrease (inventory glaze) 1)",
              "(increase (inventory glazed_pot) 1)"]
  notes: dip anywhere but facing the wheel does nothing ("nothing to dip").
