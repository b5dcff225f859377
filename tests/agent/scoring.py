"""Scoring a written-back operator against a novelty's ground truth (tests only)."""

from __future__ import annotations

from kb_agent.kb import Operator, conjuncts


def score(op: Operator, truth) -> tuple[float, float, set[str]]:
    """(precision, recall) of the operator's effects, and the required preconditions it lacks.

    Precision counts effects that are true in the world (required or side effects); recall
    counts the required effects it has."""
    effects = {str(e) for e in op.effects}
    allowed = set(truth.effects) | set(truth.side_effects)
    precision = len(effects & allowed) / len(effects) if effects else 0.0
    recall = len(effects & set(truth.effects)) / len(truth.effects)
    missing = set(truth.preconditions) - {str(p) for p in conjuncts(op.precondition)}
    return precision, recall, missing
