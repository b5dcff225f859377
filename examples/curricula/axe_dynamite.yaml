# The paper's curriculum without fire: the grid the five methods were compared on here
# (README, "The paper's five methods, RL only"). Fire RL-only costs 30k-200k env steps per
# seed with HER + transfer; without HER it was not reached.
#   kb-agent sweep examples/curricula/axe_dynamite.yaml --methods her,rapid_dqn,rapid_dqn_tl,rapid_her,rapid_her_tl \
#       --seeds 5 --budget 30000 --eval-episodes 50 --no-action-models --workers 2
domain: domains/pogostick
stages:
  - episodes: 1            # the world as the domain describes it
  - novelty: axe_to_break  # trees need an axe
  - novelty: dynamite      # the pogo stick needs iron, blasted from ore with dynamite
