"""PDDL requirement flags: those the language has, and those a KB's content needs."""

from __future__ import annotations

from typing import TYPE_CHECKING

from kb_agent.kb.effects import ForallEffect, When, walk
from kb_agent.kb.formulas import Equals, Imply, Not, Or, Quantified

if TYPE_CHECKING:
    from kb_agent.kb.base import KnowledgeBase

# every flag of PDDL 1.2 through 3.1 and PDDL+, and every flag UP's reader accepts
# (it adds :timed-initial-effects and :contingent); the reader refuses any other
KNOWN_REQUIREMENTS = frozenset({
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":equality",
    ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
    ":conditional-effects", ":fluents", ":numeric-fluents", ":object-fluents", ":adl",
    ":durative-actions", ":duration-inequalities", ":continuous-effects", ":derived-predicates",
    ":timed-initial-literals", ":timed-initial-effects", ":preferences", ":constraints",
    ":action-costs", ":time", ":hierarchy", ":method-preconditions", ":contingent",
})


def needed_requirements(kb: KnowledgeBase) -> set[str]:
    """The requirement flags a KB's content needs beyond those it declares."""
    needed: set[str] = set()
    if kb.types or any(e.type != "object" for e in kb.entities.values()):
        needed.add(":typing")
    declared = set(kb.declared_requirements)
    if kb.fluents and not {":fluents", ":numeric-fluents"} & declared:
        needed.add(":numeric-fluents")
    nodes = [n for op in kb.operators.values()
             for n in (*walk(op.precondition), *(m for e in op.effects for m in walk(e)))]
    nodes += list(walk(kb.task.goal))
    kinds = {type(n) for n in nodes}
    if Not in kinds:
        needed.add(":negative-preconditions")
    if Or in kinds or Imply in kinds:
        needed.add(":disjunctive-preconditions")
    if Equals in kinds:
        needed.add(":equality")
    if Quantified in kinds and not {":existential-preconditions", ":universal-preconditions"} & declared:
        needed.add(":quantified-preconditions")
    if When in kinds or ForallEffect in kinds:
        needed.add(":conditional-effects")
    if ":adl" in declared:  # :adl covers all of the above but fluents
        needed &= {":numeric-fluents"}
    return needed
