"""Action templates: how agent.yaml's executors name env actions, and back.

An executor's template such as ``approach {to}`` names the env action ``approach X`` under
``{to: X}``; a lifted operator's groundings whose template names one env action are that
action's family. These functions read a template against action names and states.
"""

from __future__ import annotations

import functools
import itertools
import re
from typing import Iterator

from kb_agent.kb import Operator, State


def template_match(template: str, action: str) -> dict[str, str] | None:
    """The parameter values under which a template such as ``approach {to}`` names an env
    action (``{"to": "X"}`` for ``approach X``), or None when it does not."""
    shown = _match(template, action)
    return None if shown is None else dict(shown)


@functools.lru_cache(maxsize=4096)
def _pattern(template: str) -> re.Pattern:
    return re.compile(re.sub(r"\\\{([^}]*)\\\}", r"(?P<\1>\\S+)", re.escape(template)))


@functools.lru_cache(maxsize=65536)
def _match(template: str, action: str) -> tuple[tuple[str, str], ...] | None:
    match = _pattern(template).fullmatch(action)
    return None if match is None else tuple(match.groupdict().items())


def template_params(template: str) -> list[str]:
    """The parameters a template names, in order (``approach {to}``: ``["to"]``)."""
    return re.findall(r"\{([^}]*)\}", template)


def names_an_action(template: str, actions: list[str]) -> bool:
    """Whether ``template`` names one of the env ``actions`` (under some parameter values)."""
    return any(template_match(template, a) is not None for a in actions)


def entities_in(state: State) -> list[str]:
    """The entities a state's facts name, sorted: where the free parameters of a template's
    :func:`groundings` range."""
    return sorted({x for atom in state.atoms for x in atom.args})


def groundings(op: Operator, template: str, action: str, context: list[str]) -> Iterator[tuple[str, ...]]:
    """Arguments of ``op`` under which ``template`` names ``action``: parameters the template
    shows are read off the action, the others range over ``context``."""
    shown = template_match(template, action)
    if shown is None:
        return
    names = [name.lstrip("?") for name in op.param_names]
    free = [n for n in names if n not in shown]
    for values in itertools.product(context, repeat=len(free)):
        binding = {**shown, **dict(zip(free, values))}
        yield tuple(binding[n] for n in names)
