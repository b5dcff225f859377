"""The KnowledgeBase, the centre of kb-agent: plain typed objects, no heavy imports.

Importing this package loads neither unified_planning, torch nor gymnasium.
"""

from kb_agent.kb.base import Change, KBError, KnowledgeBase, operator_era, same_parts
from kb_agent.kb.diff import KBDiff
from kb_agent.kb.elements import (
    INITIAL, Entity, EntityType, Fluent, Metric, Operator, OperatorMeta, Predicate, Provenance, RawSection, Task,
)
from kb_agent.kb.effects import Add, Delete, Effect, ForallEffect, NumericEffect, When, walk
from kb_agent.kb.formulas import (
    TRUE, And, Arith, Atom, Compare, Equals, FluentRef, Formula, Imply, Not, Num, Or, Quantified, conjuncts,
)
from kb_agent.kb.slots import PlaceholderSlots, Slot, SlotsFull
from kb_agent.kb.state import State, apply, evaluate, holds

__all__ = [
    "Add", "And", "Arith", "Atom", "Change", "Compare", "Delete", "Effect", "Entity", "EntityType", "Equals",
    "Fluent", "FluentRef", "ForallEffect", "Formula", "INITIAL", "Imply", "KBDiff", "KBError", "KnowledgeBase",
    "Metric", "Not", "Num", "NumericEffect", "Operator", "OperatorMeta", "Or", "PlaceholderSlots", "Predicate",
    "Provenance", "Quantified", "RawSection", "Slot", "SlotsFull", "State", "TRUE", "Task", "When", "apply",
    "conjuncts", "evaluate", "holds", "operator_era", "same_parts", "walk",
]
