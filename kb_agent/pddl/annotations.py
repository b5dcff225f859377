"""KB facts that PDDL has no syntax for, kept in ``;;@`` comment lines of the domain file.

Provenance of every element that is not ``initial``, placeholder slot capacities and fills,
the primitive env actions the agent knows, and operator meta (what a learned operator
supersedes, the env action an observed one is carried out by, support, success rate,
executor checkpoint, the env actions its policy is tried after). Any PDDL reader, UP and ENHSP included, sees them as comments.
Names that may hold spaces (env actions such as ``approach X``) come last on their line.
"""

from __future__ import annotations

from pathlib import PurePosixPath, PureWindowsPath

from kb_agent.errors import SourceError
from kb_agent.kb import INITIAL, KnowledgeBase, OperatorMeta
from kb_agent.kb.formulas import format_number
from kb_agent.pddl.sexpr import Source, annotations

KINDS = {"type": "types", "entity": "entities", "predicate": "predicates",
         "fluent": "fluents", "operator": "operators"}


def _word(value) -> str:
    text = format_number(value) if isinstance(value, (int, float)) else str(value)
    if not text or any(c.isspace() for c in text):
        raise ValueError(f"annotation values must be single words, got {text!r}")
    return text


def _last(value: str) -> str:
    """A value that ends its line: any words, but no newline."""
    if not value or "\n" in value or value != value.strip():
        raise ValueError(f"annotation names must be non-empty and on one line, got {value!r}")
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
    lines += [f";;@ slot {s.kind} {s.index} {_word(s.provenance)} {_last(s.name)}" for s in kb.slots.filled]
    lines += [f";;@ action {_word(provenance)} {_last(name)}" for name, provenance in kb.actions.items()]
    for kind, attr in KINDS.items():
        for name, element in getattr(kb, attr).items():
            if element.provenance != INITIAL and (kind != "entity" or element.constant):
                lines.append(f";;@ provenance {kind} {name} {_word(element.provenance)}")
    for name, op in kb.operators.items():
        lines += [f";;@ meta operator {name} {_word(k)} {_last(_word(v) if k not in ('action', 'first', 'keep') else v)}"
                  for k, v in op.meta.items()]
    return lines


def _relative_inside(path: str) -> None:
    if PurePosixPath(path).is_absolute() or PureWindowsPath(path).is_absolute() or ".." in PurePosixPath(path).parts:
        raise ValueError(f"an executor path must be relative to the domain folder and stay in it, got {path!r}")


def apply_annotations(kb: KnowledgeBase, src: Source) -> None:
    for line, words in annotations(src.text):
        try:
            _apply(kb, words)
        except (KeyError, ValueError, IndexError, TypeError) as err:
            raise SourceError(f"bad ;;@ annotation {' '.join(words)!r}: {err}", file=src.file, line=line) from None


def _apply(kb: KnowledgeBase, words: list[str]) -> None:
    if not words:
        return
    key, rest = words[0], words[1:]
    if key == "slots":
        kb.reserve_slots(**{k: int(v) for k, v in (w.split("=", 1) for w in rest)})
    elif key == "slot":  # names last: action names may hold spaces ("approach X")
        kind, index, provenance = rest[:3]
        slot = kb.fill_placeholder(kind, " ".join(rest[3:]), provenance)
        if slot.index != int(index):
            raise ValueError(f"slot {kind} {index} comes after {slot.index} filled slot(s) of its kind")
    elif key == "action":
        kb.add_action(" ".join(rest[1:]), rest[0])
    elif key == "provenance":
        kind, name, provenance = rest
        kb.set_provenance(kind, name, provenance)
    elif key == "meta":
        kind, name, meta_key, *value = rest
        if kind != "operator" or not value:
            raise ValueError("expected 'meta operator NAME KEY VALUE'")
        meta = OperatorMeta.parse(meta_key, " ".join(value))
        if meta_key == "executor":  # a checkpoint is read from the domain folder, never from elsewhere
            _relative_inside(meta["executor"])
        kb.set_operator_meta(name, **meta)
    else:
        raise ValueError(f"unknown annotation {key!r}; expected slots, slot, action, provenance or meta")
