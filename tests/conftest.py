"""Shared fixtures: where the domains and PDDL fixtures live."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOMAINS = sorted(p for p in (ROOT / "domains").iterdir() if (p / "domain.pddl").is_file())
FIXTURES_DIR = ROOT / "tests" / "fixtures"
FIXTURES = sorted(p for p in (FIXTURES_DIR / "pddl").iterdir() if (p / "domain.pddl").is_file())
POGOSTICK = ROOT / "domains" / "pogostick"


@pytest.fixture
def pogostick_kb():
    from kb_agent.pddl import read_dir

    return read_dir(POGOSTICK)


@pytest.fixture(autouse=True)
def _no_terminal_width(monkeypatch):
    """Output sized as on a pipe, whoever runs the suite: pytest-xdist's workers set COLUMNS=80,
    a terminal sets its own; a test that wants a width sets COLUMNS itself."""
    monkeypatch.delenv("COLUMNS", raising=False)
