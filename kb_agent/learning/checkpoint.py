"""Learner checkpoints on disk: a torch state_dict plus the metadata to rebuild the learner.

Files are written with `torch.save` and read with `torch.load(weights_only=True)`, so loading a
checkpoint never runs pickled code; everything in it is plain data (dicts, numbers, strings,
tensors). Anything unreadable or unexpected is refused with a `CheckpointError` naming the
file and what is wrong.
"""

from __future__ import annotations

import os
from pathlib import Path

import torch

from kb_agent.learning.errors import CheckpointError

FORMAT = "kb-agent-learner/1"
REQUIRED = {"class": str, "obs_dim": int, "goal_dim": int, "n_actions": int, "config": dict, "state_dict": dict}


def write(path: str | os.PathLike, learner_class: str, obs_dim: int, goal_dim: int, n_actions: int,
          config: dict, state_dict: dict) -> Path:
    """Write a checkpoint atomically (a killed run never leaves half a file) and return its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {"format": FORMAT, "class": learner_class, "obs_dim": obs_dim, "goal_dim": goal_dim,
               "n_actions": n_actions, "config": config,
               "state_dict": {k: v.detach().cpu() for k, v in state_dict.items()}}
    partial = path.with_name(path.name + ".partial")
    torch.save(payload, partial)
    os.replace(partial, path)
    return path


def read(path: str | os.PathLike, learner_class: str | None = None) -> dict:
    """The checkpoint's contents, checked to be of this format (and of `learner_class`, if given)."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(path, "no such checkpoint file")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises pickle, zip and runtime errors alike for bad files
        reason = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise CheckpointError(path, f"not a readable learner checkpoint ({reason})") from err
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        found = payload.get("format") if isinstance(payload, dict) else type(payload).__name__
        raise CheckpointError(path, f"not a kb-agent learner checkpoint (format {found!r}, expected {FORMAT!r})")
    for key, kind in REQUIRED.items():
        if not isinstance(payload.get(key), kind):
            raise CheckpointError(path, f"field {key!r} is missing or not a {kind.__name__}")
    if learner_class is not None and payload["class"] != learner_class:
        raise CheckpointError(path, f"holds a {payload['class']} learner, not a {learner_class}")
    return payload
