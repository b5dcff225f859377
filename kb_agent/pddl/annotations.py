"""KB facts that PDDL has no syntax for, kept in ``;;@`` comment lines of the domain file.

Provenance of every element that is not ``initial``, placeholder slot capacities and fills,
the primitive env actions the agent knows, and operator meta (support counts, success rates, executor checkpoints). Any PDDL reader,
UP and ENHSP included, sees them as comments.
"""

from __future__ import annotations

from dataclasses import replace

from kb_agent.errors import SourceError
from kb_agent.kb import INITIAL, KnowledgeBase, Slot
from kb_agent.pddl.sexpr import Source, annotations

TABLES = {"type": "types", "entity": "entities", "predicate": "predicates",
          "fluent": "fluents", "operator": "operators"}


def _word(value: str) -> str:
    if not value or any(c.isspace() for c in value):
        raise ValueError(f"annotation values must be single words, got {value!r}")
    return value


def format_annotations(kb: KnowledgeBase, objects: bool) -> list[str]:
    """Annotation lines for the problem file (``objects=True``: the provenance of its
    objects) or for the domain file (everything else)."""
    if objects:
        return [f";;@ provenance entity {e.name} {_word(e.provenance)}" for e in kb.entities.values()
                if not e.constant and e.provenance != INITIAL]
    lines = []
    capacity = kb.slots.capacity
    if any(capacity.values()):
        lines.append(";;@ slots " + " ".join(f"{k}={n}" for k, n in capacity.items()))
    lines += [f";;@ slot {s.kind} {s.index} {_word(s.provenance)} {s.name}" for s in kb.slots.filled]
    lines += [f";;@ action {_word(provenance)} {name}" for name, provenance in kb.actions.items()]
    for kind, attr in TABLES.items():
        for name, element in getattr(kb, attr).items():
            if element.provenance != INITIAL and (kind != "entity" or element.constant):
                lines.append(f";;@ provenance {kind} {name} {_word(element.provenance)}")
    for name, op in kb.operators.items():
        lines += [f";;@ meta operator {name} {_word(k)} {_word(v)}" for k, v in op.meta]
    return lines


def apply_annotations(kb: KnowledgeBase, src: Source) -> None:
    for line, words in annotations(src.text):
        try:
            _apply(kb, words)
        except (KeyError, ValueError, IndexError) as err:
            raise SourceError(f"bad ;;@ annotation {' '.join(words)!r}: {err}", file=src.file, line=line) from None


def _apply(kb: KnowledgeBase, words: list[str]) -> None:
    if not words:
        return
    key, rest = words[0], words[1:]
    if key == "slots":
        kb.slots.capacity.update({k: int(v) for k, v in (w.split("=", 1) for w in rest)})
    elif key == "slot":  # names last: action names may hold spaces ("approach axe")
        kind, index, provenance = rest[:3]
        kb.slots.filled.append(Slot(kind, int(index), " ".join(rest[3:]), provenance))
    elif key == "action":
        kb.actions[" ".join(rest[1:])] = rest[0]
    elif key == "provenance":
        kind, name, provenance = rest
        table = getattr(kb, TABLES[kind])
        table[name] = replace(table[name], provenance=provenance)
    elif key == "meta":
        _, name, meta_key, value = rest
        kb.operators[name] = kb.operators[name].with_meta(**{meta_key: value})
    else:
        raise ValueError(f"unknown annotation {key!r}; expected slots, slot, action, provenance or meta")
