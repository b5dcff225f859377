"""Curricula: the order in which novelties are injected, as data.

A curriculum file (YAML) names a domain folder and its stages; each stage adds novelties
on top of those before (they stack, as in the paper), or takes one in force away
(``remove:``, the world without it comes back)::

    domain: domains/DOMAIN
    stages:
      - novelty: A
      - novelty: B
      - novelty: C
        episodes: 5        # task episodes the agent may learn in (default 3)
        confirm: 20        # then, if RL learned an executor, episodes it is used in (default 20)
      - remove: C          # the world of the two before it again

The paper's own is shipped (``kb_agent/data/curricula/paper.yaml``, :func:`default_curriculum`).

An optional ``sweep:`` block says who runs it and how it is measured (:class:`SweepSpec`);
``kb-agent sweep`` reads it, ``kb-agent run`` ignores it, and it is no part of a run's
identity (config.json), so two sweeps of the same runs share their run directories.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path
from typing import Any

from pydantic import Field, ValidationError, field_validator, model_validator

from kb_agent.agent.methods import LearningBudget, get_method
from kb_agent.datafiles import DataModel, load
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.resources import DEFAULT_CURRICULUM, domain_dir, novelty_file, novelty_name


class Stage(DataModel):
    # a novelty's name or file (resources.NOVELTY_RULE); None: the world as the domain folder describes it
    novelty: str | None = Field(None, min_length=1)
    remove: str | None = Field(None, min_length=1)  # a novelty in force that goes away at this stage
    episodes: int = Field(3, ge=1)
    # an executor learned by RL passed its greedy test in the MDP posed at its failure, whose
    # starts are that failure's inventory on new maps; where plans on other maps reach it
    # (other counts, other sides of a target) it is put to use in this many more task
    # episodes, learning on, so that a failure there is refined before the evaluation
    confirm: int = Field(20, ge=0)

    @property
    def label(self) -> str:
        """The stage's name (its knowledge folder, the provenance of what it learns): a novelty
        file's stem or a novelty's name, as one safe folder name; two stages of the same name
        are told apart by their index."""
        if self.remove is not None:
            return f"without_{novelty_name(self.remove)}"
        return "initial" if self.novelty is None else novelty_name(self.novelty)

    @model_validator(mode="after")
    def _one_change(self) -> Stage:
        if self.novelty is not None and self.remove is not None:
            raise ValueError("a stage adds a novelty or removes one, not both")
        return self


class SweepSpec(DataModel):
    """The methods, seeds and evaluation a curriculum is measured with (command-line options
    of ``kb-agent sweep`` override each)."""

    methods: list[str] = Field(min_length=1)
    seeds: int = Field(1, ge=1)  # seeds 0 .. seeds-1
    eval_episodes: int = Field(100, ge=1)  # after each stage, learning off
    # training steps between evaluations during learning (the paper's schedule): costed by
    # ``kb-agent sweep --dry-run``; the runner evaluates once per stage, after its learning
    eval_every: int | None = Field(None, ge=1)
    budget: dict[str, Any] = Field(default_factory=dict)  # LearningBudget fields

    @field_validator("methods")
    @classmethod
    def _known_methods(cls, methods: list[str]) -> list[str]:
        for name in methods:
            try:
                get_method(name)
            except KBAgentError as err:  # pydantic reports a ValueError with the file and field
                raise ValueError(str(err)) from None
        if len(set(methods)) != len(methods):
            raise ValueError("a method is named twice")
        return methods

    @field_validator("budget")
    @classmethod
    def _a_budget(cls, budget: dict[str, Any]) -> dict[str, Any]:
        check_budget(budget)
        return budget


def check_budget(budget: dict[str, Any]) -> None:
    """LearningBudget fields of the right types (YAML's ``no`` is not a step count) and in
    range (LearningBudget's own checks: steps >= 1, threshold in [0, 1], ...)."""
    defaults = {f.name: f.default for f in fields(LearningBudget) if f.name != "overrides"}
    for name, value in budget.items():
        if name == "overrides":
            if not isinstance(value, dict):
                raise ValueError(f"overrides must be a mapping of learner settings, got {value!r}")
            continue
        if name not in defaults:
            raise ValueError(f"unknown budget field {name!r}; expected one of {', '.join(defaults)}, overrides")
        kind = type(defaults[name])
        fits = isinstance(value, bool) if kind is bool else (
            not isinstance(value, bool) and isinstance(value, (int, float) if kind is float else kind))
        if not fits:
            raise ValueError(f"budget {name} must be a {kind.__name__}, got {value!r}")
    try:
        LearningBudget(**budget)
    except KBAgentError as err:
        raise ValueError(str(err)) from None


class Curriculum(DataModel):
    domain: str
    stages: list[Stage] = Field(min_length=1)
    sweep: SweepSpec | None = Field(None, exclude=True)  # for kb-agent sweep; not part of a run's identity

    def novelties_at(self, index: int) -> list[str]:
        """The novelties in force at stage ``index``: its own and every earlier one, less those
        a stage removed."""
        active: list[str] = []
        for stage in self.stages[: index + 1]:
            if stage.novelty:
                active.append(stage.novelty)
            elif stage.remove:
                active = [n for n in active if novelty_name(n) != novelty_name(stage.remove)]
        return active

    @model_validator(mode="after")
    def _removes_what_is_in_force(self) -> Curriculum:
        for index, stage in enumerate(self.stages):
            if stage.remove and novelty_name(stage.remove) not in map(novelty_name, self.novelties_at(index - 1)):
                raise ValueError(f"stage {index} removes {stage.remove!r}, which is not in force there "
                                 f"(in force: {', '.join(self.novelties_at(index - 1)) or 'none'})")
        return self

    def novelties(self) -> list[str]:
        """The novelties in force at its last stage."""
        return self.novelties_at(len(self.stages) - 1)

    def domain_dir(self) -> Path:
        return domain_dir(self.domain)


def from_novelties(domain: str | Path, novelties: list[str], episodes: int = 3, confirm: int = 20,
                   with_initial: bool = True) -> Curriculum:
    """A curriculum of the plain world (optionally) then the novelties in order; a name with a
    leading ``-`` (``-NAME``) is a stage that removes that novelty."""
    if any(not str(n).strip(" -") for n in novelties):  # else a stage with no novelty: the plain world again
        raise KBAgentError("--novelty: expected a novelty's name or the path of a .yaml file, got an empty name")
    stages = ([Stage(novelty=None, episodes=1, confirm=confirm)] if with_initial else [])
    stages += [Stage(remove=str(n)[1:], episodes=episodes, confirm=confirm) if str(n).startswith("-")
               else Stage(novelty=str(n), episodes=episodes, confirm=confirm) for n in novelties]
    try:
        return Curriculum(domain=str(domain), stages=stages)
    except ValidationError as err:
        raise KBAgentError(f"--novelty: {err.errors()[0]['msg'].removeprefix('Value error, ')}") from None


def default_curriculum() -> Curriculum:
    """The shipped curriculum the commands run when no novelty is given
    (:data:`kb_agent.resources.DEFAULT_CURRICULUM`)."""
    return load_curriculum(DEFAULT_CURRICULUM)


def load_curriculum(path: str | Path) -> Curriculum:
    """A validated curriculum file; a bad one gets one message naming file and field."""
    curriculum = load(Curriculum, path)
    try:
        found = (curriculum.domain_dir() / "domain.pddl").is_file()
    except SourceError as err:
        raise SourceError(err.message, file=str(path), field="domain") from None
    if not found:
        raise SourceError(f"no domain.pddl in {curriculum.domain!r}", file=str(path), field="domain")
    for index, stage in enumerate(curriculum.stages):  # the world's loader says what is wrong inside one
        where = {"file": str(path), "field": f"stages.{index}.novelty"}
        try:
            found = stage.novelty is None or novelty_file(stage.novelty, curriculum.domain_dir()).is_file()
        except SourceError as err:
            raise SourceError(err.message, **where) from None
        if not found:
            raise SourceError(f"no novelty file {stage.novelty!r}", **where)
    return curriculum
