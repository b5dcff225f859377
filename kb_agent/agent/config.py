"""Every tuning number of the agent's own machinery, in one frozen place.

The learning budget (:class:`~kb_agent.agent.methods.LearningBudget`: RL steps, the success
threshold, the experiment steps of an impasse) is what a comparison of methods sets and
reports; these are the rest: how often the agent replans, how it reads luck, how it trains on.
A run writes them to its ``config.json`` (``agent_config``) beside the budget, so a run's
numbers say what produced them, and a run resumed with other ones is refused. Why each value
was chosen is in ``docs/decisions/evidence.md``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from kb_agent.errors import KBAgentError


@dataclass(frozen=True)
class AgentConfig:
    replans: int = 12  # plans per learning episode before the agent gives the episode up
    # learning off, a chance step is tried again as long as the plans last (FF-Replan's way)
    eval_replans: int = 40
    replan_every: int = 5  # experiments between plans when the models did not change (the state did)
    count_cap: int = 9  # carried counts above this look alike in an experiment's context
    luck_significance: float = 0.01  # a run of misses less likely than this under the action's rate is a gap
    luck_retries: int = 2  # more tries of a step that did nothing where its action once did otherwise
    prefix_steps: int = 1_000  # a practice start's prefix: the world's own step limit ends it well before
    training_round: int = 1_000  # the fewest steps of a round of training on after a greedy test fell short
    refine_epsilon: float = 0.3  # where an executor trained on from a new failure starts exploring
    recent_episodes: int = 20  # real episodes whose outcomes set the practice share
    first_maps: int = 2  # maps drawn for a start whose first try must fall short, before the plain start

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
                raise KBAgentError(f"agent setting {f.name} must be a number >= 0, got {value!r}")
        if not 0 < self.luck_significance < 1 or not 0 <= self.refine_epsilon <= 1:
            raise KBAgentError("agent settings: 0 < luck_significance < 1 and 0 <= refine_epsilon <= 1")

    def as_dict(self) -> dict:
        return asdict(self)


DEFAULTS = AgentConfig()

__all__ = ["DEFAULTS", "AgentConfig"]
