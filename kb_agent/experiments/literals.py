"""World rules and learned operators as normalized PDDL literals, the terms the scorer
compares (:mod:`kb_agent.experiments.scoring`).

Each world rule (``world.yaml`` patched by the novelty files) is translated into the KB's
vocabulary (the predicates and fluents ``agent.yaml`` reads ``info`` into): the preconditions
an operator for it must test, the effects it must have, and the literals that are true of it
without being required (a precondition that follows from another, an effect that happens
only sometimes). A learned operator becomes its env action and the same kind of literals.
"""

from __future__ import annotations

from dataclasses import dataclass

from kb_agent.agent.spec import DetectorMap
from kb_agent.kb import Add, Atom, Compare, Delete, FluentRef, Not, Num, NumericEffect, Operator, conjuncts
from kb_agent.world.spec import RuleSpec

DEFAULT_WORDS = DetectorMap()  # the KB's vocabulary when agent.yaml does not say otherwise


@dataclass(frozen=True)
class RuleTruth:
    """One world rule in the KB's terms, as normalized PDDL literals."""

    name: str
    action: str
    facing: str | None
    preconditions: frozenset[str]  # an operator for the rule must test these ...
    effects: frozenset[str]  # ... and have these
    implied: frozenset[str] = frozenset()  # true preconditions that follow from required ones
    side_effects: frozenset[str] = frozenset()  # true effects that need not happen every time


@dataclass(frozen=True)
class LearnedLiterals:
    """A learned operator as the scorer sees it: its env action and normalized literals."""

    name: str
    action: str
    preconditions: frozenset[str]
    effects: frozenset[str]
    facing: frozenset[str]  # entities its precondition says are faced


def rule_truth(rule: RuleSpec, words: DetectorMap = DEFAULT_WORDS) -> RuleTruth:
    """What an operator for ``rule`` must test and do, in the KB's vocabulary ``words``."""
    required, implied = _preconditions(rule, words)
    effects, side_effects = _effects(rule, words)
    text = lambda nodes: frozenset(normalize(n, words) for n in nodes)  # noqa: E731
    return RuleTruth(rule.name, rule.action, rule.when.facing, text(required), text(effects),
                     text(implied), text(side_effects))


def _preconditions(rule: RuleSpec, words: DetectorMap) -> tuple[list, list]:
    when, faced = rule.when, rule.when.facing or "?faced"  # faced states with no facing: not expressible
    inventory = lambda item: FluentRef(words.inventory, (item,))  # noqa: E731
    required: list = []
    implied: list = []  # what the world guarantees once a required literal holds
    if when.facing is not None:  # what is faced stands on the map
        required.append(Atom(words.facing, (when.facing,)))
        implied.append(Compare(">=", FluentRef(words.world, (when.facing,)), Num(1)))
    if when.selected is not None:
        required.append(Atom(words.selected, (when.selected,)))
    needs = dict(when.at_least)  # a consumed item is a requirement too: the larger one counts
    for item, change in rule.do.inventory.items():
        needs[item] = max(needs.get(item, 0), -change)
    for item, count in needs.items():
        literal = Compare(">=", inventory(item), Num(count))
        if item == when.selected and count == 1:  # a selected item is held: a count of 0 deselects it
            implied.append(literal)
        elif count > 0:
            required.append(literal)
    required += [Compare("<=", inventory(item), Num(count - 1)) for item, count in when.less_than.items()]
    required += [Atom(state, (faced,)) for state in when.faced_has]
    required += [Not(Atom(state, (faced,))) for state in when.faced_lacks]
    return required, implied


def _effects(rule: RuleSpec, words: DetectorMap) -> tuple[list, list]:
    do, faced = rule.do, rule.when.facing or "?faced"
    effects: list = [NumericEffect("increase" if change > 0 else "decrease", FluentRef(words.inventory, (item,)),
                                   Num(abs(change))) for item, change in do.inventory.items() if change]
    if do.faced is not None and do.faced != faced:
        effects += [Delete(Atom(words.facing, (faced,))), Add(Atom(words.facing, (do.faced,))),
                    NumericEffect("decrease", FluentRef(words.world, (faced,)), Num(1)),
                    NumericEffect("increase", FluentRef(words.world, (do.faced,)), Num(1))]
    effects += [Add(Atom(state, (faced,))) for state in do.add_faced_states]
    effects += [Delete(Atom(state, (faced,))) for state in do.remove_faced_states]
    effects += [Add(Atom(s, (entity,))) for entity, states in do.add_states.items() for s in states]
    effects += [Delete(Atom(s, (entity,))) for entity, states in do.remove_states.items() for s in states]
    # whichever consumed item is selected is deselected when its count drops to 0
    side_effects = [effect for item, change in do.inventory.items() if change < 0
                    for effect in (Delete(Atom(words.selected, (item,))), Add(Atom(words.selected, (words.nothing,))))]
    return effects, side_effects


def normalize(node, words: DetectorMap = DEFAULT_WORDS) -> str:
    """A literal as PDDL text in one canonical form: comparisons non-strict with the fluent on
    the left (counts are integers and never negative, so ``(< f 5)`` is ``(<= f 4)`` and
    ``(= f 0)`` is ``(<= f 0)``), numeric effects with a positive amount."""
    if isinstance(node, Compare):
        node = _canonical_compare(node, words)
    if isinstance(node, NumericEffect) and isinstance(node.value, Num) and node.value.value < 0:
        flipped = {"increase": "decrease", "decrease": "increase"}.get(node.op)
        if flipped:
            node = NumericEffect(flipped, node.fluent, Num(-node.value.value))
    return str(node)


def _canonical_compare(node: Compare, words: DetectorMap) -> Compare:
    mirror = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "="}
    if isinstance(node.left, Num) and not isinstance(node.right, Num):
        node = Compare(mirror[node.op], node.right, node.left)
    if not (isinstance(node.right, Num) and float(node.right.value).is_integer()):
        return node
    value = int(node.right.value)
    counts = isinstance(node.left, FluentRef) and node.left.fluent in (words.inventory, words.world)
    if node.op == "<":
        return Compare("<=", node.left, Num(value - 1))
    if node.op == ">":
        return Compare(">=", node.left, Num(value + 1))
    if node.op == "=" and value == 0 and counts:
        return Compare("<=", node.left, Num(0))
    return Compare(node.op, node.left, Num(value))


# --- learned operators and the score -------------------------------------------------


def learned_literals(op: Operator, action: str, words: DetectorMap = DEFAULT_WORDS) -> LearnedLiterals:
    """A learned operator's normalized literals, carried out by the env ``action``."""
    preconditions = _flatten(op.precondition)
    facing = frozenset(p.args[0] for p in preconditions
                       if isinstance(p, Atom) and p.predicate == words.facing and len(p.args) == 1)
    return LearnedLiterals(op.name, action, frozenset(normalize(p, words) for p in preconditions),
                           frozenset(normalize(e, words) for e in op.effects), facing)


def _flatten(formula) -> list:
    parts = conjuncts(formula)
    if len(parts) == 1 and parts[0] is formula:
        return [formula]
    return [literal for part in parts for literal in _flatten(part)]
