"""The world stands alone: it imports nothing of the agent side, and its ids and maps are
the same in every process."""

from __future__ import annotations

import ast
import json
import subprocess
import sys

from world_helpers import ROOT

ALLOWED = ("kb_agent.errors", "kb_agent.datafiles", "kb_agent.world")
FORBIDDEN = ("torch", "unified_planning", "up_enhsp")

PROBE = """
import json, sys
from kb_agent.world import make_env
env = make_env(sys.argv[1], novelties=["axe_to_break", "dynamite", "fire"])
obs, info = env.reset(seed=11)
for a in range(env.action_space.n):
    obs, _, _, _, info = env.step(a)
print(json.dumps([info["entity_names"], info["item_names"], info["action_names"], info["world"],
                  obs["lidar"].tolist(), env.state.grid]))
"""


def test_world_imports_only_itself_and_errors():
    for path in sorted((ROOT / "kb_agent/world").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            for name in names:
                assert not name.startswith("kb_agent") or name.startswith(ALLOWED), f"{path.name}: {name}"
                assert not name.startswith(FORBIDDEN), f"{path.name}: {name}"


def test_ids_and_maps_identical_across_processes():
    runs = [subprocess.run([sys.executable, "-c", PROBE, str(ROOT / "domains/pogostick")],
                           capture_output=True, text=True, check=True,
                           env={"PYTHONHASHSEED": seed, "PATH": ""}).stdout
            for seed in ("1", "2")]
    assert runs[0] == runs[1] and json.loads(runs[0])[0][:4] == ["air", "wall", "tree", "crafting_table"]
