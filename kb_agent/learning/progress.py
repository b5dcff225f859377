"""What a learner reports: per-episode progress (for a progress bar) and the result of `learn`."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Progress:
    """A learner's state after an episode, passed to `learn`'s callback (return False to stop)."""

    steps: int
    episodes: int
    success_rate: float
    """Over the last `success_window` episodes (or all of them, while fewer were seen)."""
    epsilon: float
    total_steps: int
    """The budget, so a progress bar knows its end."""


@dataclass
class LearnResult:
    """What one `learn` call did: budget used, whether it reached the threshold, the curve."""

    steps: int = 0
    episodes: int = 0
    reached: bool = False
    """True when the success rate over the window reached the threshold within the budget."""
    stopped: bool = False
    """True when the callback asked to stop."""
    success_curve: list[tuple[int, float]] = field(default_factory=list)
    """(steps so far, windowed success rate) after each episode."""
    episode_successes: list[bool] = field(default_factory=list)
    episode_lengths: list[int] = field(default_factory=list)
    wall_time: float = 0.0
    """Seconds spent in `learn`."""

    @property
    def final_success_rate(self) -> float:
        """The windowed success rate after the last episode (0.0 when none finished)."""
        return self.success_curve[-1][1] if self.success_curve else 0.0


class SuccessWindow:
    """Success rate over the most recent episodes, with the stop rule of the paper."""

    def __init__(self, window: int, threshold: float):
        self.window, self.threshold = window, threshold
        self._recent: deque[bool] = deque(maxlen=window)
        self.seen = 0

    def add(self, success: bool) -> None:
        self._recent.append(bool(success))
        self.seen += 1

    @property
    def rate(self) -> float:
        return sum(self._recent) / len(self._recent) if self._recent else 0.0

    @property
    def reached(self) -> bool:
        """At least a full window seen and its success rate at or above the threshold."""
        return self.seen >= self.window and self.rate >= self.threshold
