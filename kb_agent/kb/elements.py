"""The parts a KnowledgeBase is made of: types, entities, predicates, fluents, operators, tasks.

Each part is a frozen dataclass that records its *provenance*: ``"initial"`` for what the
domain file gave, or the novelty / learning step that added it (e.g.
``"learned:axe_to_break"``). Provenance is compared by equality, so it survives a PDDL
round trip (the writer stores it in ``;;@`` comments that planners ignore).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from kb_agent.kb.formulas import TRUE, Effect, Formula
from kb_agent.kb.state import State, Universe, apply, holds

INITIAL = "initial"
Params = tuple[tuple[str, str], ...]  # ((?var, type), ...)


@dataclass(frozen=True)
class EntityType:
    name: str
    parent: str = "object"
    provenance: str = INITIAL


@dataclass(frozen=True)
class Entity:
    """An object of the task; ``constant`` ones are declared by the domain itself."""

    name: str
    type: str = "object"
    constant: bool = False
    provenance: str = INITIAL


@dataclass(frozen=True)
class _Symbol:
    name: str
    params: Params = ()
    provenance: str = INITIAL

    @property
    def arity(self) -> int:
        return len(self.params)


@dataclass(frozen=True)
class Predicate(_Symbol):
    """A predicate, e.g. ``(facing ?x - physobj)``."""


@dataclass(frozen=True)
class Fluent(_Symbol):
    """A numeric function, e.g. ``(inventory ?x - physobj)``."""


@dataclass(frozen=True)
class Operator:
    """A parameterized action schema: precondition and effects over its parameters.

    ``enabled=False`` keeps a superseded operator in the KB (nothing of the original domain
    is silently lost) while the planner no longer sees it. ``meta`` holds free-form facts
    about it (for learned operators: support count, success rate, executor checkpoint).
    """

    name: str
    params: Params = ()
    precondition: Formula = TRUE
    effects: tuple[Effect, ...] = ()
    provenance: str = INITIAL
    enabled: bool = True
    meta: tuple[tuple[str, str], ...] = ()

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.params)

    def binding(self, args: tuple[str, ...]) -> dict[str, str]:
        if len(args) != len(self.params):
            raise ValueError(f"{self.name} takes {len(self.params)} arguments, got {len(args)}")
        return dict(zip(self.param_names, args))

    def applicable(self, args: tuple[str, ...], state: State, universe: Universe | None = None) -> bool:
        return holds(self.precondition.bind(self.binding(args)), state, universe)

    def apply(self, args: tuple[str, ...], state: State, universe: Universe | None = None) -> State:
        binding = self.binding(args)
        return apply(tuple(e.bind(binding) for e in self.effects), state, universe)

    def with_meta(self, **values: str) -> Operator:
        merged = {**dict(self.meta), **{k: str(v) for k, v in values.items()}}
        return replace(self, meta=tuple(sorted(merged.items())))


@dataclass(frozen=True)
class Metric:
    """The task's plan metric, e.g. ``minimize (total-cost)``; the expression as PDDL text."""

    direction: str  # "minimize" | "maximize"
    expression: str


@dataclass(frozen=True)
class Task:
    """The initial state and goal the agent must reach (a PDDL problem without its objects)."""

    name: str = "task"
    init: State = field(default_factory=State)
    goal: Formula = TRUE
    metric: Metric | None = None


@dataclass(frozen=True)
class RawSection:
    """A domain section the KB does not model (e.g. ``:derived``, ``:durative-action``),
    carried through to the written PDDL verbatim."""

    keyword: str
    text: str
    provenance: str = INITIAL

