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
side effect of the first run (e.g. an item picked up on the way) does not stay an effect
for ever.
Arguments of the superseded operator are lifted back to its parameters.

A learned operator stands for every grounding of the one it supersedes, unless the failure
was the grounding's own (:func:`failure_scope`): where the grounding names an env action
the world does not have, it is *scoped* to those arguments (``(= ?to F)``), and the
superseded operator stays for the rest, narrowed by the same equalities negated.
"""

from __future__ import annotations

import itertools
import json
from collections import Counter
from dataclasses import dataclass, field, replace
from pathlib import Path

from kb_agent.errors import KBAgentError
from kb_agent.kb import (
    Add, And, Atom, Delete, Equals, FluentRef, Formula, KnowledgeBase, Not, Num, NumericEffect, Operator,
    Provenance, State, conjuncts, walk,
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


def learned_name(kb: KnowledgeBase, superseded: str, args: tuple[str, ...], before: State, inventory: str,
                 scope: dict[str, str] | None = None) -> str:
    """``learned_<operator>[_<what it yields>][_<its scope>]_<n>``, unique in the KB (e.g.
    ``learned_op_X_1`` for an ``op`` that yields item X, ``learned_approach_F_1`` scoped to
    ``?to = F``): what it yields is the item
    whose ``inventory`` count the superseded operator grows from ``before``."""
    root = root_operator(kb, superseded)
    base, gain = f"learned_{root}", _gain(kb, root, args, before, inventory)
    for part in (gain, *(scope or {}).values()):
        if part and part not in base:
            base += f"_{part}"
    return kb.fresh_operator_name(base)


def failure_scope(op: Operator, args: tuple[str, ...], script: list[str], known: set[str]) -> dict[str, str]:
    """The arguments a failure of ``op`` under ``args`` is theirs only: where its executor's
    ``script`` (the env actions it takes there) names an action the world does not have (of
    ``known``: ``approach F`` for the free-space type F, beside ``approach X``), the
    parameters whose values that action names. No such grounding is ever carried out,
    whatever the state; any other failure may be the state's (an obstacle, a distance), and
    what RL learns for it stands for every grounding, refined where it fails under others.

    >>> approach = Operator("approach", (("?from", "object"), ("?to", "object")))
    >>> failure_scope(approach, ("X", "F"), ["approach F"], {"approach X", "approach Y"})
    {'?to': 'F'}
    >>> failure_scope(approach, ("F", "X"), ["approach X"], {"approach X", "approach Y"})
    {}
    """
    if not known:  # before first contact every action is unknown, and none is missing
        return {}
    unknown = {word for action in script if action not in known for word in action.split()[1:]}
    return {param: value for param, value in op.binding(tuple(args)).items() if value in unknown}


def scope_formula(scope: dict[str, str]) -> Formula:
    equalities = tuple(Equals(param, value) for param, value in scope.items())
    return equalities[0] if len(equalities) == 1 else And(equalities)


def narrowed(op: Operator, scope: dict[str, str]) -> Operator:
    """``op`` for every grounding but the ones ``scope`` gives (its learned operator's)."""
    return replace(op, precondition=And((*conjuncts(op.precondition), Not(scope_formula(scope)))))


def scoped(op: Operator, scope: dict[str, str]) -> Operator:
    """``op`` for the groundings ``scope`` gives only: its precondition with the equalities,
    without the exclusions of earlier scopes they contradict (the superseded operator was
    narrowed away from just these groundings)."""
    if not scope:
        return op
    equalities = conjuncts(scope_formula(scope))
    kept = [c for c in conjuncts(op.precondition)
            if not (isinstance(c, Not) and set(conjuncts(c.body)) <= set(equalities)) and c not in equalities]
    return replace(op, precondition=And((*kept, *equalities)))


def scope_of(op: Operator, superseded: Operator) -> dict[str, str]:
    """The scope a learned operator was written back with: its equalities of a parameter
    and a constant that the operator it supersedes does not have."""
    own = set(conjuncts(superseded.precondition))
    params = set(op.param_names)
    return {c.left: c.right for c in conjuncts(op.precondition)
            if isinstance(c, Equals) and c not in own and c.left in params and c.right not in params}


def _gain(kb: KnowledgeBase, root: str, args: tuple[str, ...], before: State, inventory: str) -> str | None:
    expected = kb.apply(root, args, before)
    for ref, value in sorted(expected.values.items(), key=lambda item: str(item[0])):
        old = before.values.get(ref)
        if ref.fluent == inventory and old is not None and value > old:
            return ref.args[0]
    return None


def remodel(kb: KnowledgeBase, name: str, args: tuple[str, ...], evidence: Evidence,
            provenance: Provenance | None = None, **meta) -> Operator:
    """Learn a learned operator's model again from all its evidence, keeping its meta
    (``support`` follows the evidence; ``meta`` sets more). ``provenance``: of the revision
    (default: the operator's own); from a later novelty, the old version is kept beside the
    new (:meth:`~kb_agent.kb.KnowledgeBase.revise_operator`)."""
    op = kb.operators[name]
    superseded = kb.operators[op.meta.supersedes]
    new = learn_operator(kb, superseded, args, evidence, name, op.provenance, scope_of(op, superseded))
    new = replace(new, meta=replace(op.meta, support=new.meta.support, **meta))
    if new != op:
        kb.revise_operator(name, new, provenance or op.provenance)
    return kb.operators[name]


def _lift(name: str, lifting: dict[str, str]) -> str:
    return lifting.get(name, name)


@dataclass(frozen=True)
class _Run:
    """One successful run with its arguments lifted back to the operator's parameters."""

    start: frozenset[Atom]
    end: frozenset[Atom]
    deltas: dict[FluentRef, int | float]  # fluents that changed, by how much
    ground: dict[FluentRef, int | float]  # the same, not lifted
    binding: dict[str, str]  # parameter -> the entity it stood for


def _lifted_runs(kb: KnowledgeBase, superseded: Operator, args: tuple[str, ...], evidence: Evidence) -> list[_Run]:
    """Each run lifted with the arguments it was run with: the failure's ``args`` where the
    superseded operator applied at the run's start and its effects fit the run, else the
    first grounding that did so.
    A learned ``approach`` refined from a run toward Y, after runs toward X, lifts both ends
    to ``(facing ?to)``; lifted by one grounding, the two ends differed and SAM's rule
    dropped the add."""
    runs, universe = [], kb.universe() if superseded.params else None
    for start, end in evidence.runs:
        fitting = _fitting_args(kb, superseded, args, start, end, universe)
        lifting = {arg: param for param, arg in zip(superseded.param_names, fitting)}
        lift_atoms = lambda atoms: frozenset(Atom(a.predicate, tuple(_lift(x, lifting) for x in a.args))  # noqa: E731
                                             for a in atoms)
        ground = {r: end.values[r] - start.values[r]
                  for r in end.values if r in start.values and end.values[r] != start.values[r]}
        deltas = {FluentRef(r.fluent, tuple(_lift(x, lifting) for x in r.args)): d for r, d in ground.items()}
        binding = dict(zip(superseded.param_names, fitting))
        runs.append(_Run(lift_atoms(start.atoms), lift_atoms(end.atoms), deltas, ground, binding))
    return runs


def _fitting_args(kb: KnowledgeBase, op: Operator, args: tuple[str, ...], start: State, end: State,
                  universe) -> tuple[str, ...]:
    if not op.params or _fits(op, args, start, end, universe):
        return args
    return next((candidate for candidate in itertools.product(sorted(kb.entities), repeat=len(op.params))
                 if _fits(op, candidate, start, end, universe)), args)


def _fits(op: Operator, args: tuple[str, ...], start: State, end: State, universe) -> bool:
    """Whether ``op`` applied under ``args`` at the run's start and every fact its effects
    change came out so (the atom half of ``monitor.achieved``: arguments name entities, so
    atoms tell them apart). A run toward X that started facing Y is no run of
    ``approach (F, X)``: nothing there faced F to be deleted."""
    if not op.applicable(tuple(args), start, universe):
        return False
    predicted = op.apply(tuple(args), start, universe)
    changed = predicted.atoms ^ start.atoms
    return bool(changed) and all((atom in end.atoms) == (atom in predicted.atoms) for atom in changed)


def learn_operator(kb: KnowledgeBase, superseded: Operator, args: tuple[str, ...], evidence: Evidence,
                   name: str, provenance: Provenance, scope: dict[str, str] | None = None) -> Operator:
    """The operator model of an executor from its successful runs (see the module docstring),
    for the groundings ``scope`` gives (none: all)."""
    if not evidence.runs:
        raise ValueError("an operator cannot be learned from no successful run")
    superseded = scoped(superseded, scope or {})  # the same name, for these groundings
    runs = _lifted_runs(kb, superseded, args, evidence)
    precondition = list(conjuncts(superseded.precondition))
    tested = {n.predicate for n in walk(superseded.precondition) if isinstance(n, Atom)}
    always_true = frozenset.intersection(*(run.start for run in runs))
    for atom in sorted(always_true, key=str):
        if atom.predicate in tested and atom not in precondition:
            precondition.append(atom)
    # SAM's rule: an add effect is true after every run (and was added by some run); a delete
    # effect is false after every run (and was deleted by some run)
    true_after = frozenset.intersection(*(run.end for run in runs))
    false_after = frozenset.union(*(run.start for run in runs)) - frozenset.union(*(run.end for run in runs))
    adds = true_after & frozenset.union(*(run.end - run.start for run in runs))
    deletes = false_after & frozenset.union(*(run.start - run.end for run in runs))
    adds |= _likely_values(runs, deletes, adds)
    deletes = _not_undoing(deletes, adds, set(superseded.param_names))
    effects: list = [Delete(a) for a in sorted(deletes, key=str)]
    effects += [Add(a) for a in sorted(adds, key=str)]
    for ref, delta in _constant_deltas(runs).items():
        op = "increase" if delta > 0 else "decrease"
        effects.append(NumericEffect(op, ref, Num(abs(delta))))
    pre = And(tuple(precondition)) if len(precondition) != 1 else precondition[0]
    op = Operator(name, superseded.params, pre, tuple(effects), provenance=provenance)
    return op.with_meta(supersedes=superseded.name, support=len(evidence.runs))


def _not_undoing(deletes: frozenset[Atom], adds: frozenset[Atom], params: set[str]) -> frozenset[Atom]:
    """The deletes without the ground ones a lifted add can make true: under the grounding
    where they meet, the delete would undo the operator's own add, and the runs never saw it
    (had one, the atom would have been true after it). Where every run of a learned
    ``approach`` toward X ended not facing Y, ``(not (facing Y))`` beside ``(facing ?to)``
    leaves the planner no way to face Y, and every plan needing it is searched for until
    the planner gives up (the case: docs/decisions/evidence.md)."""
    def undoes(delete: Atom, add: Atom) -> bool:
        return (delete.predicate == add.predicate and len(delete.args) == len(add.args)
                and not any(x in params for x in delete.args) and any(x in params for x in add.args)
                and all(d == a or a in params for d, a in zip(delete.args, add.args)))
    return frozenset(d for d in deletes if not any(undoes(d, a) for a in adds))


def _likely_values(runs: list[_Run], deletes: frozenset[Atom], adds: frozenset[Atom]) -> set[Atom]:
    """The likeliest end value of each one-valued predicate the effects would leave with none.

    A unary predicate true of exactly one thing in every state seen (``facing``, ``holding``)
    is one-valued. Where the runs deleted its start value but ended on different values (an
    executor that ends wherever its goal holds, facing whatever is there), SAM's rule keeps the delete
    and no add, and the planner's model is left facing nothing: no ``approach (facing ?from)``
    applies after it, and a plan that needs one is searched for until the planner gives up.
    The value seen most often at the end is added instead (ties: the first by name), as
    FF-Replan plans with the likely outcome. A learned operator succeeds when its executor's
    goal holds, whatever it ends facing, and the next step that does not apply replans."""
    states = [atoms for run in runs for atoms in (run.start, run.end)]
    likely: set[Atom] = set()
    for predicate in sorted({a.predicate for a in states[0] if len(a.args) == 1}):
        values = [[a for a in atoms if a.predicate == predicate] for atoms in states]
        one_valued = all(len(v) == 1 and len(v[0].args) == 1 for v in values)
        if not one_valued or not any(a.predicate == predicate for a in deletes) or any(
                a.predicate == predicate for a in adds):
            continue
        ends = Counter(v[0] for v in values[1::2])  # states alternate start, end
        likely.add(min(ends, key=lambda atom: (-ends[atom], str(atom))))
    return likely


def _constant_deltas(runs: list[_Run]) -> dict[FluentRef, int | float]:
    """Fluents that changed by the same non-zero amount in every run, lifted where the runs
    agree so, else as the ground fluent they agree on. Runs of a learned ``approach`` that
    each removed an obstacle gain a free cell F: ``(world ?from)`` in the runs that started
    facing F, ``(world F)`` in one that started facing Y; every one of them gained
    ``(world F)``, and only that is true of them all. (A lifted and a ground change
    can both be kept, and a grounding that binds the one to the other then adds both: the
    runs never saw that grounding.)"""
    lifted, ground = _common([run.deltas for run in runs]), _common([run.ground for run in runs])
    covered = {lift.bind(run.binding) for lift in lifted for run in runs}  # what the lifted ones say of a run
    lifted |= {ref: delta for ref, delta in ground.items() if ref not in covered}
    return dict(sorted(lifted.items(), key=lambda item: str(item[0])))


def _common(changes: list[dict[FluentRef, int | float]]) -> dict[FluentRef, int | float]:
    common = dict(changes[0])
    for change in changes[1:]:
        common = {r: d for r, d in common.items() if change.get(r) == d}
    return common
