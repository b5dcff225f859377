"""The KnowledgeBase, the centre of kb-agent: plain typed objects, no heavy imports.

Importing this package loads neither unified_planning, torch nor gymnasium.
"""

from kb_agent.kb.base import Change, KBError, KnowledgeBase
from kb_agent.kb.diff import KBDiff
from kb_agent.kb.elements import (
    INITIAL, Entity, EntityType, Fluent, Metric, Operator, Predicate, RawSection, Task,
)
from kb_agent.kb.formulas import (
    TRUE, Add, And, Arith, Atom, Compare, Delete, Equals, FluentRef, ForallEffect, Imply, Not, Num,
    NumericEffect, Or, Quantified, When, conjuncts,
)
from kb_agent.kb.slots import PlaceholderSlots, Slot, SlotsFull
from kb_agent.kb.state import State, apply, evaluate, holds

__all__ = [
    "Add", "And", "Arith", "Atom", "Change", "Compare", "Delete", "Entity", "EntityType", "Equals",
    "Fluent", "FluentRef", "ForallEffect", "INITIAL", "Imply", "KBDiff", "KBError", "KnowledgeBase",
    "Metric", "Not", "Num", "NumericEffect", "Operator", "Or", "PlaceholderSlots", "Predicate",
    "Quantified", "RawSection", "Slot", "SlotsFull", "State", "TRUE", "Task", "When", "apply",
    "conjuncts", "evaluate", "holds",
]
