"""The package works when installed: a wheel, installed (not editable) into a fresh virtualenv,
run from a directory outside the source tree, finds its shipped domains and novelties."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from tests.conftest import ROOT


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh virtualenv holding the built wheel; its dependencies come from the test's own
    environment through a path file, so nothing is downloaded."""
    base = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                    "-w", str(base / "dist"), str(ROOT)], check=True, capture_output=True)
    [wheel] = (base / "dist").glob("kb_agent-*.whl")
    venv = base / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    site = Path(subprocess.run([venv / "bin" / "python", "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                               check=True, capture_output=True, text=True).stdout.strip())
    (site / "dependencies.pth").write_text(sysconfig.get_path("purelib") + "\n")
    subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q",
                    "--no-deps", str(wheel)], check=True, capture_output=True)
    return venv


def kb_agent(venv: Path, cwd: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(venv / "bin" / "kb-agent"), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_the_installed_package_is_not_the_source_tree(installed, tmp_path):
    out = subprocess.run([installed / "bin" / "python", "-c", "import kb_agent.resources as r; "
                          "print(r.__file__); print(r.shipped_domains()); print(len(r.shipped_novelties())); "
                          "print(len(list(r.DOMAINS.glob('*/novelties/*.yaml'))))"],
                         cwd=tmp_path, capture_output=True, text=True, check=True).stdout.splitlines()
    assert out[0].startswith(str(installed)) and not out[0].startswith(str(ROOT / "kb_agent"))
    assert "pogostick" in out[1] and int(out[2]) >= 9
    # each domain folder's own novelties ship too, every one of them
    assert int(out[3]) == len(list((ROOT / "kb_agent" / "data" / "domains").glob("*/novelties/*.yaml"))) > 0


def test_plan_a_shipped_domain_by_name(installed, tmp_path):
    result = kb_agent(installed, tmp_path, "plan", "pogostick")
    assert result.returncode == 0, result.stderr
    assert "(craft_pogo_stick)" in result.stdout.splitlines() and "plan length" in result.stderr


def test_run_a_shipped_novelty_by_name(installed, tmp_path):
    result = kb_agent(installed, tmp_path, "run", "pogostick", "--novelty", "axe_to_break", "--eval-episodes", "3",
                      "--quiet", "--run-dir", "run")
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert (tmp_path / "run" / "knowledge" / "01_axe_to_break" / "domain.pddl").is_file()


@pytest.mark.slow
def test_demo_from_an_installed_package(installed, tmp_path):
    result = kb_agent(installed, tmp_path, "demo", "--eval-episodes", "5", timeout=1800)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert (tmp_path / "runs" / "demo" / "report.html").is_file()
