"""What a recovery attempt leaves on record: what failed, how it was closed, at what cost."""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.diagnosis import Diagnosis


@dataclass
class LearningRecord:
    """One recovery attempt: what failed, what was learned, at what cost."""

    label: str
    failed_operator: str
    diagnosis: Diagnosis | None
    steps: int
    episodes: int
    reached: bool
    wall_time: float
    success_curve: list[tuple[int, float]]
    operators: list[str] | None = None  # the written-back operator(s), when the gap was closed
    evaluation: float = 0.0  # greedy success rate of the executor after learning
    closed_by: str = "rl"  # "rl": a learned executor; "models": the planner with observed action models
    experiments: int = 0  # actions tried to learn what they do

    def __post_init__(self) -> None:
        self.operators = list(self.operators or [])
