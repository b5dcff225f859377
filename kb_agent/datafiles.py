"""Data files (YAML) validated into pydantic models, with one clear message when bad.

Shared by world files, novelties, agent.yaml and curricula: the message names the file,
the field and what was expected.
"""

from __future__ import annotations

import reprlib
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from kb_agent.errors import SourceError
from kb_agent.files import read_text

Model = TypeVar("Model", bound=BaseModel)


class DataModel(BaseModel):
    """A part of a data file: unknown keys refused, and values of the declared type only
    (strict: ``true`` is not a count, ``"3"`` not a number, ``"no"`` not a flag; a float
    field takes an integer)."""

    model_config = ConfigDict(extra="forbid", strict=True)


class FrozenModel(DataModel):
    """A part of a data file that is immutable once validated."""

    model_config = ConfigDict(frozen=True)


MAX_NODES = 100_000  # YAML nodes a data file may expand to (aliases counted each time used)
_SHORT = reprlib.Repr()
_SHORT.maxstring, _SHORT.maxother, _SHORT.maxlist, _SHORT.maxdict = 60, 60, 6, 6


def format_validation_error(err: ValidationError) -> tuple[str, str]:
    """The first pydantic error as (field path, message saying what was expected)."""
    first = err.errors()[0]
    field = ".".join(str(part) for part in first["loc"])
    message = first["msg"]
    if first["type"] != "missing":
        message += f" (got {_SHORT.repr(first.get('input'))})"
    return field, message


def read_yaml(path: Path) -> dict[str, Any]:
    """A YAML file's top-level mapping, or a SourceError saying why there is none."""
    text = read_text(path)
    loader = yaml.SafeLoader(text)
    try:  # composed first, so its size with aliases expanded is known before anything is built
        node = loader.get_single_node()
        if node is not None and _expanded_size(node, {}) > MAX_NODES:
            raise SourceError(f"expands to more than {MAX_NODES:,} YAML nodes (aliases of aliases?)", file=str(path))
        if node is not None:
            _refuse_duplicate_keys(node, loader, str(path), (), set())
        data = None if node is None else loader.construct_document(node)
    except yaml.YAMLError as err:
        line = getattr(getattr(err, "problem_mark", None), "line", None)
        raise SourceError(f"not valid YAML: {' '.join(str(err).split())}", file=str(path),
                          line=None if line is None else line + 1) from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise SourceError("expected a mapping at the top level", file=str(path))
    return data


def _expanded_size(node: yaml.Node, sizes: dict[int, int]) -> int:
    """How many nodes a composed YAML node stands for once every alias is expanded."""
    if id(node) not in sizes:
        sizes[id(node)] = 1  # a node met again inside itself (a recursive alias) counts once
        children = node.value if isinstance(node, (yaml.SequenceNode, yaml.MappingNode)) else ()
        parts = [x for pair in children for x in pair] if isinstance(node, yaml.MappingNode) else children
        sizes[id(node)] = 1 + sum(min(_expanded_size(child, sizes), MAX_NODES + 1) for child in parts)
    return sizes[id(node)]


def _refuse_duplicate_keys(node: yaml.Node, loader: yaml.SafeLoader, file: str,
                           where: tuple[str, ...], seen_nodes: set[int]) -> None:
    """A SourceError at the second of two equal keys in one mapping: YAML lets the last one
    win without a word, so a value the author meant would be silently dropped. Checked on the
    composed nodes, before merge keys (``<<``) are flattened: overriding a merged key is fine."""
    if id(node) in seen_nodes:
        return
    seen_nodes.add(id(node))
    if isinstance(node, yaml.SequenceNode):
        for index, child in enumerate(node.value):
            _refuse_duplicate_keys(child, loader, file, (*where, str(index)), seen_nodes)
    if not isinstance(node, yaml.MappingNode):
        return
    first_line: dict[Any, int] = {}
    for key_node, value_node in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge" or not isinstance(key_node, yaml.ScalarNode):
            continue
        key = loader.construct_object(key_node)
        line = key_node.start_mark.line + 1
        if key in first_line:
            raise SourceError(f"key {key!r} given twice in one mapping (first on line {first_line[key]}); "
                              "expected each key once", file=file, line=line, field=".".join(where) or None)
        first_line[key] = line
        _refuse_duplicate_keys(value_node, loader, file, (*where, str(key)), seen_nodes)


def validate(model: type[Model], data: dict[str, Any], file: str) -> Model:
    try:
        return model.model_validate(data)
    except ValidationError as err:
        field, message = format_validation_error(err)
        raise SourceError(message, file=file, field=field) from None


def load(model: type[Model], path: str | Path) -> Model:
    """A YAML file validated into ``model``."""
    return validate(model, read_yaml(Path(path)), str(path))
