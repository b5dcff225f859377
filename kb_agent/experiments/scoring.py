"""Scoring the operators learned for a novelty against the world rules it adds or changes.

The world's rules (``world.yaml`` patched by the novelty files) are the truth the agent never
reads. Each rule, and each learned operator, is translated into the KB's terms as normalized
literals (:mod:`kb_agent.experiments.literals`). A stage's learned operators
(enabled, observed or learned, with that stage's novelty in their provenance or revised in
the stage) are matched to its rules by env action and faced entity (an operator that tests
no facing matches every rule of its action) and scored taken together: precision is the
share of their literals that are true of the rules they match, recall the share of the
rules' required literals that some matched operator has. Literals are compared as
normalized PDDL text.

Two preconditions are implied rather than required: ``(>= (world X) 1)`` beside ``(facing
X)`` (what is faced stands on the map) and ``(>= (inventory i) 1)`` beside ``(holding i)`` (a
count of 0 deselects the item); a domain may write the first for one operator and not for
another, and neither is wrong. Recall taken together lets one operator's
literal cover another's gap, so a matched operator that lacks a literal of its only rule is
listed as a gap (an unsafe operator, not a lower score).

Not scored: the decision-list order of an action's rules (an operator true where its rule
fires, but silent about an earlier rule of the same action that would apply instead), the
rules a novelty leaves unchanged or removes, learned operators that match none of the
novelty's rules (listed apart), earlier operators still enabled for a rule the novelty
changed (listed as not revised), and learned operators with no single env action (an RL
executor that supersedes nothing carried out by one action; listed as skipped).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from kb_agent.agent.spec import load_agent_spec
from kb_agent.errors import KBAgentError, SourceError
from kb_agent.experiments.literals import LearnedLiterals, RuleTruth, learned_literals, rule_truth
from kb_agent.experiments.rundir import is_after
from kb_agent.files import read_json, read_records
from kb_agent.kb import KnowledgeBase, Operator
from kb_agent.resources import domain_dir
from kb_agent.world.novelty import load_novelty
from kb_agent.world.spec import RuleSpec


@dataclass(frozen=True)
class Ratio:
    """hits / total, kept as counts so sums over stages stay exact; None when total is 0."""

    hits: int
    total: int

    @property
    def value(self) -> float | None:
        return self.hits / self.total if self.total else None

    def __str__(self) -> str:
        return "-" if self.value is None else f"{self.value:.2f} ({self.hits}/{self.total})"


@dataclass(frozen=True)
class StageScore:
    """A stage's learned operators scored against its novelty's rules, taken together."""

    stage: str
    rules: tuple[str, ...]  # the truth rules: the novelty's added and changed rules
    matched: dict[str, tuple[str, ...]]  # rule -> learned operators matched to it
    pre_precision: Ratio
    pre_recall: Ratio
    eff_precision: Ratio
    eff_recall: Ratio
    unmatched_rules: tuple[str, ...]  # truth rules no learned operator matches (recall 0 for them)
    unscored: tuple[str, ...]  # learned operators matching no truth rule, or skipped (with why)
    untrue: tuple[tuple[str, str, str], ...] = ()  # (operator, part, literal) true of none of its rules
    missing: tuple[tuple[str, str, str], ...] = ()  # (rule, part, literal) no matched operator has
    gaps: tuple[tuple[str, str, str], ...] = ()  # (operator, part, literal) of its one rule, another has it
    revised: tuple[str, ...] = ()  # operators of an earlier novelty this stage changed


def matches(rule: RuleTruth, learned: LearnedLiterals) -> bool:
    """Same env action, and the rule's faced entity among the operator's. A rule that faces
    nothing in particular matches every operator of its action, and an operator that tests no
    facing every rule of its action: it claims to work wherever they do."""
    return learned.action == rule.action and (
        rule.facing is None or not learned.facing or rule.facing in learned.facing)


def score(stage: str, rules: list[RuleTruth], learned: list[LearnedLiterals],
          skipped: tuple[str, ...] = ()) -> StageScore:
    """The learned operators scored against the rules, taken together (module docstring)."""
    matched = {rule.name: [op for op in learned if matches(rule, op)] for rule in rules}
    used = [op for op in learned if any(op in ops for ops in matched.values())]
    untrue = [(op.name, part, literal) for op in used
              for part, literal in _untrue(op, [rule for rule in rules if op in matched[rule.name]])]
    missing = [(rule.name, part, literal) for rule in rules for part in PARTS
               for literal in sorted(getattr(rule, part) - _union(matched[rule.name], part))]

    def precision(part: str) -> Ratio:
        total = sum(len(getattr(op, part)) for op in used)
        return Ratio(total - sum(1 for _, p, _ in untrue if p == part), total)

    def recall(part: str) -> Ratio:
        total = sum(len(getattr(rule, part)) for rule in rules)
        return Ratio(total - sum(1 for _, p, _ in missing if p == part), total)

    return StageScore(
        stage, tuple(rule.name for rule in rules), {name: tuple(op.name for op in ops) for name, ops in matched.items()},
        precision("preconditions"), recall("preconditions"), precision("effects"), recall("effects"),
        tuple(name for name, ops in matched.items() if not ops),
        tuple(f"{op.name} (matches no rule of the novelty)" for op in learned if op not in used) + skipped,
        tuple(untrue), tuple(missing), tuple(_gaps(rules, matched)))


PARTS = ("preconditions", "effects")


def _untrue(op: LearnedLiterals, rules: list[RuleTruth]) -> list[tuple[str, str]]:
    """The operator's literals true of none of the rules it matches, as (part, literal)."""
    true = {"preconditions": frozenset().union(*(r.preconditions | r.implied for r in rules)),
            "effects": frozenset().union(*(r.effects | r.side_effects for r in rules))}
    return [(part, literal) for part in PARTS for literal in sorted(getattr(op, part) - true[part])]


def _gaps(rules: list[RuleTruth], matched: dict[str, list[LearnedLiterals]]) -> list[tuple[str, str, str]]:
    """Required literals of the one rule an operator matches that it lacks but another matched
    operator has (those no operator has are ``missing``)."""
    gaps = []
    for rule in rules:
        for op in matched[rule.name]:
            if sum(op in ops for ops in matched.values()) == 1:
                gaps += [(op.name, part, literal) for part in PARTS for literal in
                         sorted((getattr(rule, part) & _union(matched[rule.name], part)) - getattr(op, part))]
    return gaps


def _union(ops: list[LearnedLiterals], part: str) -> frozenset[str]:
    return frozenset().union(*(getattr(op, part) for op in ops))


# --- a run directory ---------------------------------------------------------------------


def score_run(run_dir: str | Path) -> list[StageScore]:
    """Every novelty stage of a run (``kb-agent run --run-dir``), scored on the KB it left."""
    from kb_agent.pddl import read_dir

    run_dir = Path(run_dir)
    records, domain = _run_records(run_dir)
    scores, previous = [], None
    for record in records:
        folder = run_dir / "knowledge" / f"{record['index']:02d}_{record['stage']}"
        if not (folder / "domain.pddl").is_file():
            raise SourceError(f"no knowledge folder {folder.name} for stage {record['stage']!r}", file=str(run_dir))
        kb = read_dir(folder)
        if record["novelties"]:  # the world as the domain describes it has nothing to score
            scores.append(_score_stage(record, domain, folder, kb, previous))
        previous = kb
    return scores


def _run_records(run_dir: Path) -> tuple[list[dict], str]:
    """The stage records of a run and its domain, or one error saying it is not a run."""
    metrics, config = run_dir / "metrics.jsonl", run_dir / "config.json"
    if not (metrics.is_file() and config.is_file() and (run_dir / "knowledge").is_dir()):
        raise KBAgentError(f"{run_dir}: not a run directory (expected metrics.jsonl, config.json and knowledge/ "
                           "from kb-agent run --run-dir)")
    try:
        domain = read_json(config)["curriculum"]["domain"]
        records = [{key: r[key] for key in ("index", "stage", "novelties")} for r in read_records(metrics)
                   if not is_after(r)]
    except (KeyError, TypeError) as err:
        raise SourceError(f"not a run's config.json and metrics.jsonl ({type(err).__name__}: {err})",
                          file=str(run_dir)) from None
    return records, domain


def truth_rules(domain: str, novelties: list[str]) -> list[RuleSpec]:
    """The rules the last novelty adds or changes, as they stand once all are applied."""
    from kb_agent.world import build_world

    rules = {rule.name: rule for rule in build_world(domain, novelties).rules}
    truth = load_novelty(novelties[-1], domain_dir(domain)).ground_truth
    names = [*truth.added_rules, *truth.changed_rules]
    if missing := [name for name in names if name not in rules]:
        raise SourceError(f"ground truth names rules the patched world lacks: {missing}",
                          file=novelties[-1], field="ground_truth")
    return [rules[name] for name in names]


def stage_operators(kb: KnowledgeBase, previous: KnowledgeBase | None, stage: str) -> tuple[list[Operator], list[str]]:
    """The enabled observed and learned operators of a stage: those with its novelty in their
    provenance, and those it revised (the agent keeps an operator's first provenance when a
    later novelty changes its precondition or effects); the second list names the revised."""
    before = previous.operators if previous is not None else {}
    chosen, revised = [], []
    for op in kb.enabled_operators():
        if op.provenance.origin not in ("observed", "learned"):
            continue
        old = before.get(op.name)
        changed = old is not None and (old.precondition, old.effects, old.enabled) != (op.precondition, op.effects, True)
        if op.provenance.novelty == stage or changed:
            chosen.append(op)
            revised += [op.name] if op.provenance.novelty != stage else []
    return chosen, revised


def _score_stage(record: dict, domain: str, folder: Path, kb: KnowledgeBase,
                 previous: KnowledgeBase | None) -> StageScore:
    spec = load_agent_spec(folder)
    operators, revised = stage_operators(kb, previous, record["stage"])
    learned, skipped = [], []
    for op in operators:
        action = env_action(op, kb, spec.executors)
        if action is None:
            skipped.append(f"{op.name} (skipped: no single env action)")
        else:
            learned.append(learned_literals(op, action, spec.detector))
    truth = load_novelty(record["novelties"][-1], domain_dir(domain)).ground_truth
    rules = [rule_truth(rule, spec.detector) for rule in truth_rules(domain, record["novelties"])]
    changed = [rule for rule in rules if rule.name in truth.changed_rules]
    stale = not_revised(kb, [op for op in kb.enabled_operators() if op not in operators], changed, spec)
    return replace(score(record["stage"], rules, learned, tuple(skipped + stale)), revised=tuple(revised))


def not_revised(kb: KnowledgeBase, others: list[Operator], changed: list[RuleTruth], spec) -> list[str]:
    """Earlier operators (initial ones too) still enabled as models of a rule the novelty
    changed: the KB keeps believing the old rule there, which no score shows."""
    notes = []
    for op in others:
        action = env_action(op, kb, spec.executors)
        literals = learned_literals(op, action, spec.detector) if action else None
        names = [rule.name for rule in changed if literals and matches(rule, literals)]
        if names:
            notes.append(f"{op.name} (an earlier model of {', '.join(names)}, not revised)")
    return notes


def env_action(op: Operator, kb: KnowledgeBase, executors: dict[str, list[str]]) -> str | None:
    """The one env action an operator is carried out by: its own (an observed operator), the
    one of the operator it supersedes (a learned one), or agent.yaml's when it names a single
    action without parameters; None otherwise."""
    seen = set()
    while op.name not in seen:
        seen.add(op.name)
        if op.meta.action:
            return op.meta.action
        if op.meta.supersedes not in kb.operators:
            break
        op = kb.operators[op.meta.supersedes]
    steps = executors.get(op.name, [])
    return steps[0] if len(steps) == 1 and "{" not in steps[0] else None
