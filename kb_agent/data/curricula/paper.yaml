# The paper's curriculum: what `kb-agent demo` and `kb-agent bench agent` run when no
# --novelty is given. Format: kb_agent/experiments/curriculum.py (the same as
# examples/curricula/, which adds a sweep block).
domain: pogostick
stages:
  - episodes: 1            # the world as the domain describes it
  - novelty: axe_to_break  # trees need an axe
  - novelty: dynamite      # the pogo stick needs iron, blasted from ore with dynamite
  - novelty: fire          # the blast sets the crafting table on fire
