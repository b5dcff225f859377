"""The agent: detector, executors, monitor, diagnosis, and the plan-act-learn loop.

It talks to the world only through the gymnasium API: observations, the documented
``info`` fields and action names; it never reads world.yaml or novelty files.
"""

from kb_agent.agent.agent import Agent, EpisodeResult, LearningRecord
from kb_agent.agent.methods import METHODS, LearningBudget, get_method
from kb_agent.agent.reporter import QuietReporter, Reporter

__all__ = ["Agent", "EpisodeResult", "LearningBudget", "LearningRecord", "METHODS", "QuietReporter",
           "Reporter", "get_method"]
