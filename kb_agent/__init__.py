"""kb-agent: symbolic-first, knowledge-based agents that keep working when their world changes.

The KnowledgeBase (:mod:`kb_agent.kb`) is the centre; planning, the world, the agent and
the learners all point at it. Importing this package loads nothing heavy.
"""

__version__ = "0.1.0"
