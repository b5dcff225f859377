# The paper's curriculum: each novelty stacks on those before.
#   kb-agent run --curriculum examples/pogostick_curriculum.yaml --method rapid_her_tl --budget 400000
domain: domains/pogostick
stages:
  - episodes: 1            # the world as the domain describes it
  - novelty: axe_to_break  # trees need an axe
  - novelty: dynamite      # the pogo stick needs iron, blasted from ore with dynamite
  - novelty: fire          # the blast sets the crafting table on fire
