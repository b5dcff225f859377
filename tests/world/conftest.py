"""Fixtures of the world tests."""

from __future__ import annotations

import pytest

from world_helpers import WORLD_IDS, WORLDS


@pytest.fixture(params=WORLDS, ids=WORLD_IDS)
def world(request):
    """(domain, novelty stack) of every world: each domain, and each novelty in its own world."""
    return request.param
