"""Data files (YAML) validated into pydantic models, with one clear message when bad.

Shared by world files, novelties, agent.yaml and curricula: the message names the file,
the field and what was expected.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from kb_agent.errors import SourceError

Model = TypeVar("Model", bound=BaseModel)


class FrozenModel(BaseModel):
    """A part of a data file: unknown keys refused, immutable once validated."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def format_validation_error(err: ValidationError) -> tuple[str, str]:
    """The first pydantic error as (field path, message saying what was expected)."""
    first = err.errors()[0]
    field = ".".join(str(part) for part in first["loc"])
    message = first["msg"]
    if first["type"] != "missing":
        message += f" (got {first.get('input')!r})"
    return field, message


def read_yaml(path: Path) -> dict[str, Any]:
    """A YAML file's top-level mapping, or a SourceError saying why there is none."""
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SourceError("file not found", file=str(path)) from None
    except yaml.YAMLError as err:
        line = getattr(getattr(err, "problem_mark", None), "line", None)
        raise SourceError(f"not valid YAML: {err}", file=str(path),
                          line=None if line is None else line + 1) from None
    if not isinstance(data, dict):
        raise SourceError("expected a mapping at the top level", file=str(path))
    return data


def validate(model: type[Model], data: dict[str, Any], file: str) -> Model:
    try:
        return model.model_validate(data)
    except ValidationError as err:
        field, message = format_validation_error(err)
        raise SourceError(message, file=file, field=field) from None


def load(model: type[Model], path: str | Path) -> Model:
    """A YAML file validated into ``model``."""
    return validate(model, read_yaml(Path(path)), str(path))
