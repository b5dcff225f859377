"""No unused imports, undefined names or other pyflakes faults in the package and tests."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from tests.conftest import ROOT


def test_pyflakes_checks_pass():
    beside_python = Path(sys.executable).parent / "ruff"
    ruff = str(beside_python) if beside_python.exists() else shutil.which("ruff")
    assert ruff, "ruff is not installed (it comes with the dev extra: pip install -e '.[dev]')"
    out = subprocess.run([ruff, "check", "--select", "F", "kb_agent", "tests", "examples"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_every_module_imports():
    import importlib
    import pkgutil

    import kb_agent

    for module in pkgutil.walk_packages(kb_agent.__path__, "kb_agent."):
        importlib.import_module(module.name)
    assert "kb_agent.cli" in sys.modules
