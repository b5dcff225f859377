"""Role experiments: a known operator tried with another entity in the place of one that is gone.

When a novelty moves a role (a station X gone, a new entity Y doing X's part), no
plan exists, and no single action facing the new entity teaches anything while the things
the operator consumes are not carried. The KB already says what the operator needs; the
hypothesis to test is that the new entity plays the gone one's part. The experiment's
context is the operator's precondition with the gone entity replaced by the new one, reached
with the planner (the KB's own operators gather what it needs); there the operator's action
is tried once, and its outcome, like every step, is evidence for the action models.

An entity is *gone* when the world counts none of it where the KB's operators need it, had
none when the episode began (a source the agent used up itself has not moved its part) and
the KB's operators cannot make one. Every entity the world counts some of that is new in
this novelty or in the domain file is a candidate, the new ones first: a role may also move
onto an entity the KB knew. An item plays a role too: one an operator consumes that none is
carried of and nothing can make any more (its maker now makes a new item, say), with a new
item carried in its place. Nothing here knows any entity's name.
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.sources import Impasse, ProbeOutcome, Refusal
from kb_agent.agent.store import ExecutorStore
from kb_agent.kb import INITIAL, Atom, Compare, FluentRef, Formula, KnowledgeBase, State, conjuncts


@dataclass(frozen=True)
class RoleProbe:
    """Try ``operator``'s ``action`` with ``new`` where its precondition names ``gone``."""

    operator: str
    action: str
    gone: str
    new: str
    context: Formula  # the operator's precondition, ``gone`` replaced by ``new``

    def __str__(self) -> str:
        return f"{self.action} with {self.new} in the place of {self.gone} (as {self.operator} needs)"

    def refused_step(self) -> Refusal:
        """The step this experiment takes, as refused where its context held: the new thing in
        the old one's place may be wanted in another amount."""
        return Refusal(self.operator, (), self.action, self.context)


def role_probes(kb: KnowledgeBase, store: ExecutorStore, state: State, new: set[str], world: str,
                inventory: str = "", reached: set[str] | None = None, start: State | None = None) -> list[RoleProbe]:
    """The role experiments the state allows, the operators of the domain file first in
    their order: each operator without parameters carried out by one env action, whose
    precondition names a gone entity, once per present entity.

    Gone is a station or source the world counts none of, named in an atom (what is faced),
    that none stood of at ``start`` (where the episode began) and ``reached`` holds no way to
    make, or, with ``reached`` (the facts the relaxation reaches, :func:`~kb_agent.kb.reachability.reached`),
    an item none is carried of and no operator can make any more, named in a count of the
    ``inventory`` fluent (what an operator consumes: a new item made in its place). Present is
    an entity the world counts some of, the new ones first, then the domain file's; for an
    item, a new one carried."""
    count = {ref.args[0]: v for ref, v in state.values.items() if ref.fluent == world and ref.args}
    held = {ref.args[0]: v for ref, v in state.values.items() if ref.fluent == inventory and ref.args}
    initial = {e for e, ent in kb.entities.items() if ent.provenance == INITIAL}
    spent = {e for e in initial if held.get(e, 0) <= 0 and f"({inventory} {e}) up" not in reached} \
        if reached is not None and inventory else set()
    # a part moves from an entity the world had none of when the episode began (not one the
    # agent used up) and the KB cannot make: to a new entity first, then to one the KB knew
    at_start = {ref.args[0]: v for ref, v in start.values.items() if ref.fluent == world and ref.args} \
        if start is not None else count
    gone = {e for e in initial if count.get(e, 1) == 0 and at_start.get(e, 1) == 0
            and (reached is None or f"({world} {e}) up" not in reached)}
    stands = [*sorted(e for e in new if count.get(e, 0) > 0),
              *sorted(e for e in initial - gone - set(new) if count.get(e, 0) > 0)]
    carried = sorted(e for e in new if held.get(e, 0) > 0)
    probes = []
    for name, op in kb.operators.items():
        executor = store.get(name)
        actions = executor.actions(()) if executor is not None and not op.params and op.enabled else []
        if len(actions) != 1:
            continue
        parts = list(conjuncts(op.precondition))
        faced = {arg for part in parts if isinstance(part, Atom) for arg in part.args}
        consumed = {ref.args[0] for part in parts if isinstance(part, Compare)
                    for ref in (part.left, part.right) if isinstance(ref, FluentRef) and ref.fluent == inventory}
        for entity, others in [*((e, stands) for e in sorted(faced & gone)),
                               *((e, carried) for e in sorted(consumed & spent))]:
            probes += [RoleProbe(name, actions[0], entity, other, op.precondition.bind({entity: other}))
                       for other in others if other != entity]
    return probes


class RoleSource:
    """Role experiments, each (operator, new entity) once per impasse."""

    kind, lifelong = "role", False

    def __init__(self) -> None:
        self.made: set[tuple[str, str, str]] = set()

    def candidates(self, impasse: Impasse) -> list[RoleProbe]:
        return [probe for probe in role_probes(impasse.trial, impasse.store, impasse.state, impasse.new,
                                               impasse.names.world, impasse.names.inventory, impasse.reached,
                                               impasse.start)
                if (probe.operator, probe.gone, probe.new) not in self.made]

    def observe(self, probe: RoleProbe, outcome: ProbeOutcome) -> None:
        self.made.add((probe.operator, probe.gone, probe.new))


__all__ = ["RoleProbe", "RoleSource", "role_probes"]
