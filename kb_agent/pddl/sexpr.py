"""S-expressions with source positions: the first stage of reading PDDL.

Every token remembers its line and column, so every later error can say where it is.
Comments run from ``;`` to the end of the line; lines starting with ``;;@`` are KB
annotations (provenance, slots) and lines starting with ``;;|`` hold disabled operators.
Both are comments to every other PDDL reader.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from kb_agent.errors import SourceError

# A section keyword heading a list nested inside another section means that section was left open.
SECTIONS = frozenset((":action", ":predicates", ":functions", ":types", ":constants", ":requirements",
                      ":derived", ":durative-action", ":process", ":event", ":objects", ":init", ":goal",
                      ":metric", ":constraints"))
# Lists nest at most this deep. Real domains nest a few dozen levels; every later stage
# (formulas, the writer, UP's reader) recurses once or more per level, and this bound keeps
# all of them within Python's recursion limit.
MAX_DEPTH = 40
# ASCII whitespace only: a non-breaking or zero-width space is part of a token, and refused there
_TOKEN = re.compile(r"\s+|;[^\n]*|\(|\)|[^\s();]+", re.ASCII)


@dataclass(frozen=True)
class Token:
    text: str
    line: int
    column: int

    @property
    def lower(self) -> str:
        return self.text.lower()


@dataclass
class SList:
    """A parenthesized list; ``line``/``column`` point at its opening parenthesis and
    ``start``/``end`` are its offsets in the text (for carrying sections through verbatim)."""

    items: list[SList | Token]
    line: int
    column: int
    start: int = 0
    end: int = 0

    def head(self) -> str:
        """The lowercased first token, or '' if the list is empty or starts with a list."""
        return self.items[0].lower if self.items and isinstance(self.items[0], Token) else ""


SExpr = SList | Token


@dataclass
class Source:
    """PDDL text with its file name, for messages."""

    text: str
    file: str = "<string>"

    def error(self, message: str, at: SExpr | None = None) -> SourceError:
        line, column = (at.line, at.column) if at is not None else (None, None)
        return SourceError(message, file=self.file, line=line, column=column)


def parse(source: Source) -> SList:
    """The single top-level list of a PDDL file."""
    stack: list[SList] = []
    top: list[SExpr] = []
    line, line_start = 1, 0
    for match in _TOKEN.finditer(source.text):
        text = match.group()
        column = match.start() - line_start + 1
        if text == "(":
            if len(stack) == MAX_DEPTH:
                raise source.error(f"lists nested more than {MAX_DEPTH} deep", Token(text, line, column))
            stack.append(SList([], line, column, match.start()))
        elif text == ")":
            if not stack:
                raise source.error("unbalanced ')': no '(' is open here", Token(text, line, column))
            done = stack.pop()
            done.end = match.end()
            (stack[-1].items if stack else top).append(done)
        elif text[0] not in " \t\n\r\f\v;":
            token = Token(text, line, column)
            if not (text.isascii() and text.isprintable()):
                raise source.error(_unprintable(text), token)
            if len(stack) > 2 and not stack[-1].items and token.lower in SECTIONS:
                raise source.error(f"unbalanced '(': this list is not closed before the {token.text} "
                                   f"section at line {line}", stack[1])
            (stack[-1].items if stack else top).append(token)
        newlines = text.count("\n")
        if newlines:
            line += newlines
            line_start = match.start() + text.rindex("\n") + 1
    if stack:
        raise source.error("unbalanced '(': this list is never closed", stack[-1])
    lists = [x for x in top if isinstance(x, SList)]
    stray = [x for x in top if isinstance(x, Token)]
    if stray:
        raise source.error(f"unexpected {stray[0].text!r} outside the (define ...) form", stray[0])
    if len(lists) != 1:
        where = lists[1] if len(lists) > 1 else None
        raise source.error("expected exactly one (define ...) form" + ("" if lists else ", found none"), where)
    return lists[0]


def _unprintable(text: str) -> str:
    bad = next(c for c in text if not (c.isascii() and c.isprintable()))
    return (f"{text!a} holds {bad!a}, which PDDL cannot hold outside a comment "
            "(names are ASCII: a letter, then letters, digits, '-' and '_')")


def to_text(node: SExpr) -> str:
    """An s-expression as one line of PDDL: tokens as written, one space apart."""
    if isinstance(node, Token):
        return node.text
    return "(" + " ".join(to_text(item) for item in node.items) + ")"


def annotations(text: str) -> list[tuple[int, list[str]]]:
    """The ``;;@`` annotation lines: (line number, words after the marker)."""
    result = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith(";;@"):
            result.append((number, stripped[3:].split()))
    return result


def uncomment_disabled(text: str) -> str:
    """The text with ``;;|`` lines turned back into PDDL and everything else blanked,
    keeping line numbers, so disabled operators parse with true positions."""
    out = []
    for line in text.splitlines():
        stripped = line.lstrip()
        out.append(" " * (len(line) - len(stripped) + 3) + stripped[3:] if stripped.startswith(";;|") else "")
    return "\n".join(out)
