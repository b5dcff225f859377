"""Selection experiments: the refused step tried again with another item held (selected).

Where the world refused an operator whose precondition held, what it also needs may be an
item in hand: a tool, or one of its own ingredients. Nothing new need be faced or carried
there, so the one-step experiments see nothing to try. The hypothesis for each item the
KB can make held (:func:`selectable`) is that holding it is the missing condition; the experiment's context is the failed grounding's precondition with that item
held, reached with the planner at whatever depth the item is made (carried now, or gathered
or crafted several steps away), and there the action is tried once.

Items are tried in order of how near they are: carried now first, then those the planner
must produce, each once per impasse; one already held where the step was refused, or held
when the action was tried since the novelty, is no hypothesis. An operator whose precondition
already names what is held has no such hypothesis either, nor a lifted one (with parameters):
what tells its refused groundings from the others is their arguments (a gate the inquiry
learns, :func:`~kb_agent.agent.action_models.rules.suspicions`), and an item held where one
of them was next tried would join its learned rules as a condition by coincidence. Nothing here knows any item's name.
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.sources import Impasse, ProbeOutcome, refusal_of
from kb_agent.kb import And, Atom, Compare, FluentRef, Formula, KnowledgeBase, Num, conjuncts, walk
from kb_agent.kb.effects import Add


@dataclass(frozen=True)
class SelectionProbe:
    """Try ``operator``'s ``action`` where its precondition holds with ``item`` held."""

    operator: str
    action: str
    item: str
    context: Formula

    def __str__(self) -> str:
        return f"{self.action} with {self.item} selected (does {self.operator} need it held?)"

    def refused_step(self) -> None:
        return None  # a refusal with the item held is the selection source's own answer (observe)


class SelectionSource:
    """Selection experiments on the refused step (see the module docstring), per impasse."""

    kind, lifelong = "selection", False

    def __init__(self) -> None:
        self.made: set[str] = set()

    def candidates(self, impasse: Impasse) -> list[SelectionProbe]:
        failure, kb, names = impasse.failure, impasse.kb, impasse.names
        refused = refusal_of(kb, impasse.store, failure)
        if refused is None or kb.operators[refused.operator].params or names.selected not in kb.predicates \
                or not kb.operators[refused.operator].applicable(failure.args, failure.before):
            return []
        action, precondition = refused.action, refused.precondition
        if any(isinstance(n, Atom) and n.predicate == names.selected for n in walk(precondition)):
            return []
        held = {a.args[0] for s in (failure.before, *impasse.tried(action)) for a in s.atoms
                if a.predicate == names.selected}
        carried = lambda item: impasse.state.values.get(FluentRef(names.inventory, (item,)), 0) > 0  # noqa: E731
        items = sorted((i for i in selectable(kb, names.selected) if i not in held and i not in self.made),
                       key=lambda i: (not carried(i), i))
        return [SelectionProbe(failure.operator, action, item,
                               And((*conjuncts(precondition), Atom(names.selected, (item,)),
                                    Compare(">=", FluentRef(names.inventory, (item,)), Num(1)))))
                for item in items]

    def observe(self, probe: SelectionProbe, outcome: ProbeOutcome) -> None:
        self.made.add(probe.item)


def selectable(kb: KnowledgeBase, selected: str) -> list[str]:
    """The entities some enabled operator of the KB makes held (an effect adding the
    ``selected`` atom of a parameter or a constant), over the parameter's type."""
    universe, found = kb.universe(), set()
    for op in kb.enabled_operators():
        types = dict(op.params)
        for effect in op.effects:
            atom = getattr(effect, "atom", None)
            if isinstance(effect, Add) and atom.predicate == selected and len(atom.args) == 1:
                arg = atom.args[0]
                found |= set(universe.get(types[arg], ())) if arg in types else {arg}
    return sorted(found)


__all__ = ["SelectionProbe", "SelectionSource"]
