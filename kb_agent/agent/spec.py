"""The domain folder's ``agent.yaml``: placeholder capacities, operator -> action mapping,
and how the detector reads ``info`` into the KB's predicates and fluents.

The world never reads this file; the agent never reads ``world.yaml``.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from kb_agent.datafiles import DataModel, load


class Placeholders(DataModel):
    entities: int = Field(8, ge=0)
    actions: int = Field(8, ge=0)
    goals: int = Field(8, ge=0)


class DetectorMap(DataModel):
    """Which KB symbol each documented ``info`` field becomes."""

    facing: str = "facing"  # info["facing"] = e       -> (facing e)
    selected: str = "holding"  # info["selected"] = i  -> (holding i)
    nothing: str = "air"  # what is held / faced when info says None
    world: str = "world"  # info["world"][e] = n      -> (= (world e) n)
    inventory: str = "inventory"  # info["inventory"][i] = n -> (= (inventory i) n)


class AgentSpec(DataModel):
    placeholders: Placeholders = Placeholders()
    executors: dict[str, list[str]]
    detector: DetectorMap = DetectorMap()


def load_agent_spec(domain_dir: str | Path) -> AgentSpec:
    """The validated agent.yaml of a domain folder."""
    return load(AgentSpec, Path(domain_dir) / "agent.yaml")
