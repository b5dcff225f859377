"""Write-back: a learned executor becomes an operator of the KB, learned from what it did.

In the spirit of SAM / N-SAM (Stern & Juba; Mordoch et al.), from the successful runs of the
executor (start state, end state):

- preconditions: the superseded operator's own (the planner's reason to choose it), plus
  the literals over its predicates that held at *every* observed start (conservative);
  numeric bounds only over fluents the superseded operator already tests, never over
  static ones;
- effects: what fits *every* run: an atom added by some run and true after all of them, an
  atom deleted by some run and false after all of them, a numeric change of the same amount
  every time; side effects included;
- the number of runs that support it, kept in the operator's meta.

Every new successful run refines the model (an effect not seen again is dropped), so a
side effect of the first run (e.g. picking up the axe) does not stay an effect for ever.
Arguments of the superseded operator are lifted back to its parameters.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field, replace
from pathlib import Path

from kb_agent.errors import KBAgentError
from kb_agent.kb import (
    Add, And, Atom, Delete, FluentRef, KnowledgeBase, Num, NumericEffect, Operator, Provenance, State, conjuncts,
    walk,
)


@dataclass
class Evidence:
    """Successful runs of an executor: (start, end) pairs in KB terms."""

    runs: list[tuple[State, State]] = field(default_factory=list)

    def add(self, start: State, end: State) -> None:
        self.runs.append((start, end))

    def save(self, path: Path) -> None:
        """As JSON beside the executor's checkpoint, so a resumed run keeps refining from
        all the runs seen, not from none."""
        path.write_text(json.dumps([[a.to_data(), b.to_data()] for a, b in self.runs]))

    @classmethod
    def load(cls, path: Path) -> Evidence:
        if not path.is_file():
            return cls()
        try:
            return cls([(State.from_data(a), State.from_data(b)) for a, b in json.loads(path.read_text())])
        except (ValueError, TypeError, KeyError, IndexError) as err:
            raise KBAgentError(f"{path}: not an evidence file ({err})") from None


def root_operator(kb: KnowledgeBase, name: str) -> str:
    """The operator of the initial domain that a chain of learned operators supersedes."""
    while kb.operators[name].meta.supersedes is not None:
        name = kb.operators[name].meta.supersedes
    return name


def learned_name(kb: KnowledgeBase, superseded: str, args: tuple[str, ...], before: State, inventory: str) -> str:
    """``learned_<operator>[_<what it yields>]_<n>``, unique in the KB (e.g.
    ``learned_break_tree_log_1``): what it yields is the item whose ``inventory`` count the
    superseded operator grows from ``before``."""
    root = root_operator(kb, superseded)
    base, gain = f"learned_{root}", _gain(kb, root, args, before, inventory)
    if gain and gain not in base:
        base += f"_{gain}"
    return kb.fresh_operator_name(base)


def _gain(kb: KnowledgeBase, root: str, args: tuple[str, ...], before: State, inventory: str) -> str | None:
    expected = kb.apply(root, args, before)
    for ref, value in sorted(expected.values.items(), key=lambda item: str(item[0])):
        old = before.values.get(ref)
        if ref.fluent == inventory and old is not None and value > old:
            return ref.args[0]
    return None


def remodel(kb: KnowledgeBase, name: str, args: tuple[str, ...], evidence: Evidence, **meta) -> Operator:
    """Learn a learned operator's model again from all its evidence, keeping its meta
    (``support`` follows the evidence; ``meta`` sets more)."""
    op = kb.operators[name]
    superseded = kb.operators[op.meta.supersedes]
    new = learn_operator(kb, superseded, args, evidence, name, op.provenance)
    new = replace(new, meta=replace(op.meta, support=new.meta.support, **meta))
    if new != op:
        kb.replace_operator(name, new)
    return new


def _lift(name: str, lifting: dict[str, str]) -> str:
    return lifting.get(name, name)


def learn_operator(kb: KnowledgeBase, superseded: Operator, args: tuple[str, ...], evidence: Evidence,
                   name: str, provenance: Provenance) -> Operator:
    """The operator model of an executor from its successful runs (see the module docstring)."""
    if not evidence.runs:
        raise ValueError("an operator cannot be learned from no successful run")
    lifting = {arg: param for param, arg in zip(superseded.param_names, args)}
    lift_atom = lambda a: Atom(a.predicate, tuple(_lift(x, lifting) for x in a.args))  # noqa: E731
    lift_ref = lambda r: FluentRef(r.fluent, tuple(_lift(x, lifting) for x in r.args))  # noqa: E731
    precondition = list(conjuncts(superseded.precondition))
    tested = {n.predicate for n in walk(superseded.precondition) if isinstance(n, Atom)}
    always_true = frozenset.intersection(*(start.atoms for start, _ in evidence.runs))
    for atom in sorted(always_true, key=str):
        lifted = lift_atom(atom)
        if atom.predicate in tested and lifted not in precondition:
            precondition.append(lifted)
    # SAM's rule: an add effect is true after every run (and was added by some run); a delete
    # effect is false after every run (and was deleted by some run)
    true_after = frozenset.intersection(*(end.atoms for _, end in evidence.runs))
    false_after = frozenset.union(*(start.atoms for start, _ in evidence.runs)) - frozenset.union(
        *(end.atoms for _, end in evidence.runs))
    adds = true_after & frozenset.union(*(end.atoms - start.atoms for start, end in evidence.runs))
    deletes = false_after & frozenset.union(*(start.atoms - end.atoms for start, end in evidence.runs))
    if not superseded.params:  # runs of other groundings are not told apart (see _likely_values)
        adds |= _likely_values(evidence, deletes, adds)
    effects: list = [Delete(lift_atom(a)) for a in sorted(deletes, key=str)]
    effects += [Add(lift_atom(a)) for a in sorted(adds, key=str)]
    for ref, delta in _constant_deltas(evidence).items():
        op = "increase" if delta > 0 else "decrease"
        effects.append(NumericEffect(op, lift_ref(ref), Num(abs(delta))))
    pre = And(tuple(precondition)) if len(precondition) != 1 else precondition[0]
    op = Operator(name, superseded.params, pre, tuple(effects), provenance=provenance)
    return op.with_meta(supersedes=superseded.name, support=len(evidence.runs))


def _likely_values(evidence: Evidence, deletes: frozenset[Atom], adds: frozenset[Atom]) -> set[Atom]:
    """The likeliest end value of each one-valued predicate the effects would leave with none.

    A unary predicate true of exactly one thing in every state seen (``facing``, ``holding``)
    is one-valued. Where the runs deleted its start value but ended on different values (a
    trade from 2 steps away ends facing air, a wall or a tree), SAM's rule keeps the delete
    and no add, and the planner's model is left facing nothing: no ``approach (facing ?from)``
    applies after it, and a plan that needs one is searched for until the planner gives up.
    The value seen most often at the end is added instead (ties: the first by name), as
    FF-Replan plans with the likely outcome. A learned operator succeeds when its executor's
    goal holds, whatever it ends facing, and the next step that does not apply replans.

    Only for an operator without parameters: the evidence does not say which arguments each
    run had, so the ends of ``approach tree`` and ``approach crafting_table`` runs would look
    like varied outcomes of one (a known gap: such an operator loses ``(facing ?to)``)."""
    states = [state for run in evidence.runs for state in run]
    likely: set[Atom] = set()
    for predicate in sorted({a.predicate for a in states[0].atoms if len(a.args) == 1}):
        values = [[a for a in state.atoms if a.predicate == predicate] for state in states]
        one_valued = all(len(v) == 1 and len(v[0].args) == 1 for v in values)
        if not one_valued or not any(a.predicate == predicate for a in deletes) or any(
                a.predicate == predicate for a in adds):
            continue
        ends = Counter(v[0] for v in values[1::2])  # states alternate start, end
        likely.add(min(ends, key=lambda atom: (-ends[atom], str(atom))))
    return likely


def _constant_deltas(evidence: Evidence) -> dict[FluentRef, int | float]:
    """Fluents that changed by the same non-zero amount in every run."""
    deltas: dict[FluentRef, int | float] | None = None
    for start, end in evidence.runs:
        run = {ref: end.values[ref] - start.values[ref] for ref in end.values
               if ref in start.values and end.values[ref] != start.values[ref]}
        deltas = run if deltas is None else {r: d for r, d in deltas.items() if run.get(r) == d}
    return dict(sorted((deltas or {}).items(), key=lambda item: str(item[0])))
