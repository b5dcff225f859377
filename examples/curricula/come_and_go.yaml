# Novelties that come and go: each of the paper's three is added, then taken away (fire
# needs dynamite, so fire goes before dynamite does). A removal stage is the world before
# the novelty again; the KB should act there at once (no RL, no experiments), and the KB the
# curriculum ends with should still act in every world it passed through.
#   kb-agent sweep examples/curricula/come_and_go.yaml --seeds 5 --workers 2
#   kb-agent bench curriculum runs/sweeps/come_and_go
domain: domains/pogostick
stages:
  - episodes: 1
  - novelty: axe_to_break
  - remove: axe_to_break
  - novelty: dynamite
  - novelty: fire
  - remove: fire
  - remove: dynamite
sweep:
  methods: [infogain]
  seeds: 5
  eval_episodes: 100
