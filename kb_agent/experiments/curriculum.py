"""Curricula: the order in which novelties are injected, as data.

A curriculum file (YAML) names a domain folder and its stages; each stage adds novelties
on top of those before (they stack, as in the paper: axe, then dynamite, then fire)::

    domain: domains/pogostick
    stages:
      - novelty: axe_to_break
      - novelty: dynamite
      - novelty: fire
        episodes: 5        # task episodes the agent may learn in (default 3)
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from kb_agent.datafiles import load
from kb_agent.errors import SourceError
from kb_agent.resources import domain_dir


class Stage(BaseModel):
    model_config = ConfigDict(extra="forbid")
    novelty: str | None = None  # None: the world as the domain folder describes it
    episodes: int = Field(3, ge=1)

    @property
    def label(self) -> str:
        return self.novelty or "initial"


class Curriculum(BaseModel):
    model_config = ConfigDict(extra="forbid")
    domain: str
    stages: list[Stage] = Field(min_length=1)

    def novelties_at(self, index: int) -> list[str]:
        """The novelties in force at stage ``index``: its own and every earlier one."""
        return [s.novelty for s in self.stages[: index + 1] if s.novelty]

    def domain_dir(self) -> Path:
        return domain_dir(self.domain)


def from_novelties(domain: str | Path, novelties: list[str], episodes: int = 3,
                   with_initial: bool = True) -> Curriculum:
    """A curriculum of the plain world (optionally) then the novelties in order."""
    stages = ([Stage(novelty=None, episodes=1)] if with_initial else [])
    stages += [Stage(novelty=n, episodes=episodes) for n in novelties]
    return Curriculum(domain=str(domain), stages=stages)


def load_curriculum(path: str | Path) -> Curriculum:
    """A validated curriculum file; a bad one gets one message naming file and field."""
    curriculum = load(Curriculum, path)
    try:
        found = (curriculum.domain_dir() / "domain.pddl").is_file()
    except SourceError as err:
        raise SourceError(err.message, file=str(path), field="domain") from None
    if not found:
        raise SourceError(f"no domain.pddl in {curriculum.domain!r}", file=str(path), field="domain")
    return curriculum
