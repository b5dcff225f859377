"""The agent: one room per concern.

- :mod:`.agent`: the plan-act-monitor loop (:class:`Agent`); :mod:`.her_agent`: the pure-HER
  baseline, sharing the loop's episode start;
- :mod:`.detector`, :mod:`.monitor`, :mod:`.diagnosis`: what the agent sees, whether an
  operator did what the KB said, and what is new when it did not;
- :mod:`.recovery`: from a failure to a closed gap (diagnose, models or RL, write back);
- :mod:`.action_models`: the transition log, rules learned from it, and rules put into a KB;
- :mod:`.rl`, :mod:`.mdp`, :mod:`.encoding`, :mod:`.methods`: RL executors (the paper's);
- :mod:`.writeback`: operators learned from executors' runs; :mod:`.store`: the executors.

It talks to the world only through the gymnasium API: observations, the documented
``info`` fields and action names; it never reads world.yaml or novelty files.
"""

from kb_agent.agent.agent import Agent, EpisodeResult
from kb_agent.agent.her_agent import HERAgent
from kb_agent.agent.methods import METHODS, LearningBudget, get_method
from kb_agent.agent.records import LearningRecord
from kb_agent.agent.reporter import QuietReporter, Reporter



def agent_class(method: str) -> type[Agent]:
    """The agent a method runs in: :class:`Agent` (planning), or :class:`HERAgent` for ``her``."""
    return Agent if get_method(method).planning else HERAgent


__all__ = ["Agent", "EpisodeResult", "HERAgent", "LearningBudget", "LearningRecord", "METHODS", "QuietReporter",
           "Reporter", "agent_class", "get_method"]
