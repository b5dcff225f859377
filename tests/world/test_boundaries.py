"""The world's ids and maps are the same in every process (what it may import:
tests/test_layers.py)."""

from __future__ import annotations

import json
import subprocess
import sys

from world_helpers import ROOT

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


def test_ids_and_maps_identical_across_processes():
    runs = [subprocess.run([sys.executable, "-c", PROBE, str(ROOT / "domains/pogostick")],
                           capture_output=True, text=True, check=True,
                           env={"PYTHONHASHSEED": seed, "PATH": ""}).stdout
            for seed in ("1", "2")]
    assert runs[0] == runs[1] and json.loads(runs[0])[0][:4] == ["air", "wall", "tree", "crafting_table"]
