"""The parts a KnowledgeBase is made of: types, entities, predicates, fluents, operators, tasks.

Each part is a frozen dataclass that records its :class:`Provenance`: ``initial`` for what
the domain file gave, or the origin and novelty of what came later (``learned:N`` for an
operator written back after learning in the novelty ``N``). Provenance
survives a PDDL round trip: the writer stores it in ``;;@`` comments that planners ignore.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

from kb_agent.kb.effects import Effect
from kb_agent.kb.formulas import TRUE, Formula
from kb_agent.kb.state import State, Universe, apply, holds

Params = tuple[tuple[str, str], ...]  # ((?var, type), ...)


@dataclass(frozen=True)
class Provenance:
    """Where a piece of knowledge came from: its origin, the novelty it was met in (if any),
    and how many env steps the agent had spent on that novelty when it was added (if known).

    Origins the agent uses: ``initial`` (the domain file), ``novelty`` (named by a diagnosis),
    ``learned`` (written back from an RL executor), ``observed`` (an action model learned
    from transitions); users may give any word (``example``).

    >>> str(Provenance("learned", "some_novelty", 2011))
    'learned:some_novelty@2011'
    >>> Provenance.parse("observed:other") == Provenance("observed", "other")
    True
    """

    origin: str
    novelty: str | None = None
    step: int | None = None

    def __post_init__(self) -> None:
        for part in (self.origin, self.novelty or "x"):
            if not part or any(c.isspace() or c in ":@" for c in part):
                raise ValueError(f"provenance parts must be single words without ':' or '@', got {part!r}")

    @classmethod
    def parse(cls, text: str | Provenance) -> Provenance:
        """``origin[:novelty][@step]`` (what ``str`` gives back), or a Provenance as it is."""
        if isinstance(text, Provenance):
            return text
        rest, _, step = str(text).partition("@")
        origin, _, novelty = rest.partition(":")
        return cls(origin, novelty or None, int(step) if step else None)

    def __str__(self) -> str:
        novelty = f":{self.novelty}" if self.novelty else ""
        return f"{self.origin}{novelty}" + (f"@{self.step}" if self.step is not None else "")


INITIAL = Provenance("initial")


class _Part:
    """What the parts share: a provenance given as text is parsed on creation."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "provenance", Provenance.parse(self.provenance))


@dataclass(frozen=True)
class EntityType(_Part):
    name: str
    parent: str = "object"
    provenance: Provenance = INITIAL


@dataclass(frozen=True)
class Entity(_Part):
    """An object of the task; ``constant`` ones are declared by the domain itself."""

    name: str
    type: str = "object"
    constant: bool = False
    provenance: Provenance = INITIAL


@dataclass(frozen=True)
class _Symbol(_Part):
    name: str
    params: Params = ()
    provenance: Provenance = INITIAL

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
class OperatorMeta:
    """What the KB knows of how an operator came to be and how well it does, beyond PDDL."""

    supersedes: str | None = None  # the operator this learned one stands in for
    action: str | None = None  # the one env action an observed operator is carried out by
    support: int | None = None  # successful runs or transitions it was learned from
    success_rate: float | None = None  # greedy success of its executor when written back
    learn_steps: int | None = None  # env steps its executor learned for
    executor: str | None = None  # the executor's checkpoint, relative to the domain folder
    first: str | None = None  # env actions (templates, ", "-joined) tried before a learned policy
    keep: str | None = None  # what its executor leaves for the rest of the plan ("fluent arg.. amount", ", "-joined)
    # a version kept where it no longer holds: the novelty it was revised in last (when not its
    # provenance's), the novelty that retired it (disabled it or revised it), and its new version
    revised: str | None = None
    retired: str | None = None
    successor: str | None = None

    def items(self) -> list[tuple[str, int | float | str]]:
        """The facts that are set, in field order."""
        return [(f.name, getattr(self, f.name)) for f in fields(self) if getattr(self, f.name) is not None]

    @classmethod
    def parse(cls, key: str, text: str) -> dict[str, int | float | str]:
        """One fact read back from text, as a keyword for ``replace``; ValueError when bad."""
        kinds = {f.name: f.type for f in fields(cls)}
        if key not in kinds:
            raise ValueError(f"unknown operator meta {key!r}; expected one of {', '.join(kinds)}")
        kind = kinds[key].split(" | ")[0]
        return {key: int(text) if kind == "int" else float(text) if kind == "float" else text}


@dataclass(frozen=True)
class Operator(_Part):
    """A parameterized action schema: precondition and effects over its parameters.

    ``enabled=False`` keeps a superseded operator in the KB (nothing of the original domain
    is silently lost) while the planner no longer sees it. ``meta`` says where a learned
    operator came from and how well it does (:class:`OperatorMeta`).
    """

    name: str
    params: Params = ()
    precondition: Formula = TRUE
    effects: tuple[Effect, ...] = ()
    provenance: Provenance = INITIAL
    enabled: bool = True
    meta: OperatorMeta = OperatorMeta()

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

    def with_meta(self, **values) -> Operator:
        """A copy with these :class:`OperatorMeta` facts set (None clears one)."""
        return replace(self, meta=replace(self.meta, **values))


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
    provenance: Provenance = INITIAL

