# An effect change by chance (NovelGym's rdb): one break of a tree in five yields a second
# tree log (a rule with chance 0.2 tried before break_tree; on a miss break_tree fires as
# before). Nothing fails; the monitor sees an unexpected log after a lucky break.
name: lucky_break
description: Breaking a tree yields an extra tree log one time in five.
world: trading
rules:
  add:
    - name: lucky_break
      action: break
      chance: 0.2
      when: {facing: tree}
      do: {faced: air, inventory: {tree_log: 2, sapling: 1}}
ground_truth:
  added_rules: [lucky_break]
  expected_failure: null
  failure_kind: unexpected_effect
  notes: >-
    The plan still reaches the goal. Each break of a tree gives 2 logs with probability 0.2
    (and the sapling as always), so the plan's two breaks show the unexpected log in about
    36% of episodes (1 - 0.8^2) and none in the others.
