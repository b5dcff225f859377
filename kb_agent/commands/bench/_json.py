"""The one JSON document a bench target prints with ``--json``."""

from __future__ import annotations

import argparse
import json
import math


def add_json_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the measurements as JSON")


def finite(value):
    """``value`` with every NaN and infinity, in dicts, lists and tuples too, as None: JSON has
    neither, and a script reading the document should not meet ``NaN``."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: finite(v) for key, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value


def print_json(document: dict) -> None:
    """``document`` on stdout as one JSON document, NaN and infinity as null."""
    print(json.dumps(finite(document), indent=2, allow_nan=False))
