"""What is new to the KB: the entities, states and actions a novelty brought, and the facts of
a state about them. Experiments (:mod:`kb_agent.agent.curiosity`) look for contexts with new
facts; the RL executors' archive (:mod:`kb_agent.agent.archive`) groups the states it returns
to by them; knowledge-guided exploration (:mod:`kb_agent.agent.rl`) favours new actions.
"""

from __future__ import annotations

from kb_agent.agent.config import DEFAULTS
from kb_agent.kb import INITIAL, Atom, FluentRef, KnowledgeBase, State



def new_entities(kb: KnowledgeBase) -> set[str]:
    """The entities the KB learned of since its domain file (a novelty's)."""
    return {e for e, ent in kb.entities.items() if ent.provenance != INITIAL}


def is_new_action(kb: KnowledgeBase, action: str, new: set[str]) -> bool:
    """An env action the KB learned of since the start, or one naming a new entity."""
    return kb.actions.get(action, INITIAL) != INITIAL or bool(set(action.split()) & new)


def new_things(kb: KnowledgeBase, novelty: str) -> set[str]:
    """The entities and entity states (predicates) ``novelty`` brought, or, when it brought
    none, all those learned since the domain file."""
    states = {p for p, pred in kb.predicates.items() if pred.provenance != INITIAL}
    new = new_entities(kb) | states
    current = {n for n in new if (kb.entities.get(n) or kb.predicates[n]).provenance.novelty == novelty}
    return current or new


def carried(state: State, inventory: str) -> tuple[tuple[str, int], ...]:
    """The items a state carries, with how many (capped at the agent's ``count_cap``), sorted."""
    return tuple(sorted((ref.args[0], min(v, DEFAULTS.count_cap)) for ref, v in state.values.items()
                        if ref.fluent == inventory and v > 0))


def new_facts(state: State, new: set[str], marked: set[Atom | FluentRef], facing: str,
              inventory: str) -> frozenset[tuple]:
    """The facts of a state about new things (entities, states, and a new thing gone from
    where it was seen: ``marked`` holds the atoms of new states seen so far, and the world
    counts of new entities seen in the world), the new items carried (with how many), and
    what is faced when it is one of those things: an action acts on what is faced, so facing
    an entity in a new state is another context than facing something else while it is in
    that state, and a target approached with a new obstacle gone is another than with it
    there."""
    atoms = {m for m in marked if isinstance(m, Atom)}
    facts = {(atom.predicate, *atom.args) for atom in state.atoms if atom.predicate in new or new & set(atom.args)}
    facts |= {("lacks", atom.predicate, *atom.args) for atom in atoms - state.atoms}
    facts |= {("lacks", ref.fluent, *ref.args) for ref in marked - atoms if state.values.get(ref, 0) <= 0}
    touched = {arg for fact in facts for arg in fact[1:]} - {m.predicate if isinstance(m, Atom) else m.fluent
                                                              for m in marked}
    facts |= {(atom.predicate, *atom.args) for atom in state.atoms
              if atom.predicate == facing and touched & set(atom.args)}
    return frozenset(facts | {("carries", item, n) for item, n in carried(state, inventory) if item in new})


def present(state: State, new: set[str], world: str) -> frozenset[str]:
    """The new entities a state's world holds: a context holds them or not, as it holds atoms."""
    return frozenset(ref.args[0] for ref, v in state.values.items()
                     if ref.fluent == world and v > 0 and ref.args and ref.args[0] in new)


__all__ = ["carried", "is_new_action", "new_entities", "new_facts", "new_things", "present"]
