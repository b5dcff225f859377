"""The monitor: after each operator, compare what the KB expected with what was observed.

A failure is a typed record: the world refused the operator (no action had an effect), an
expected effect is missing, or something changed that nobody predicted (which may be a
beneficial surprise). Only what the KB can name is compared: the detected state is in KB
terms.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from kb_agent.kb import KnowledgeBase, State


class FailureKind(str, enum.Enum):
    PRECONDITION = "precondition"  # the world refused: the actions had no effect
    MISSING_EFFECT = "missing_effect"  # something happened, but not what was expected
    UNEXPECTED_EFFECT = "unexpected_effect"  # what was expected happened, and more


@dataclass(frozen=True)
class Failure:
    kind: FailureKind
    operator: str
    args: tuple[str, ...]
    before: State
    expected: State
    observed: State
    missing: tuple[str, ...] = ()  # expected facts / values not observed, as PDDL text
    unexpected: tuple[str, ...] = ()  # observed changes not expected
    reason: str = ""  # the world's own word on the last refused action

    @property
    def blocking(self) -> bool:
        """Whether the plan cannot go on as it is (an unexpected extra alone does not block)."""
        return self.kind is not FailureKind.UNEXPECTED_EFFECT


def achieved(before: State, expected: State, observed: State) -> bool:
    """Whether every change the KB expected happened, counts at least as far as expected."""
    for atom in expected.atoms ^ before.atoms:
        if (atom in observed.atoms) != (atom in expected.atoms):
            return False
    for ref, value in expected.values.items():
        old, seen = before.values.get(ref), observed.values.get(ref)
        if value == old:
            continue
        if seen is None or old is None or (seen < value if value > old else seen > value):
            return False
    return True


def differences(expected: State, observed: State) -> tuple[list[str], list[str]]:
    """Facts expected but not observed, and facts observed but not expected, as PDDL text."""
    missing = sorted(str(x) for x in expected.atoms - observed.atoms)
    unexpected = sorted(str(x) for x in observed.atoms - expected.atoms)
    for ref in sorted(set(expected.values) | set(observed.values), key=str):
        e, o = expected.values.get(ref), observed.values.get(ref)
        if e != o:
            missing.append(f"(= {ref} {e})")
            unexpected.append(f"(= {ref} {o})")
    return missing, unexpected


def check(kb: KnowledgeBase, operator: str, args: tuple[str, ...], before: State, observed: State,
          any_effect: bool, reason: str = "") -> Failure | None:
    """The failure of one operator execution, or None when the world did what the KB said."""
    expected = kb.apply(operator, args, before)
    if expected == observed:
        return None
    missing, unexpected = differences(expected, observed)
    if not any_effect or before == observed:
        kind = FailureKind.PRECONDITION
    elif achieved(before, expected, observed):
        kind = FailureKind.UNEXPECTED_EFFECT
    else:
        kind = FailureKind.MISSING_EFFECT
    return Failure(kind, operator, tuple(args), before, expected, observed,
                   tuple(missing), tuple(unexpected), reason)
