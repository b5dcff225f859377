"""Q networks: small MLPs from a fixed-size input (observation [+ goal]) to one value per action.

Sizes never change when a novelty adds entities or actions: the agent reserves placeholder
slots in the observation, goal and action vectors, which is what lets transfer copy weights.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence

import torch
from torch import nn

from kb_agent.learning.errors import TransferError


def q_network(input_dim: int, n_actions: int, hidden_sizes: Sequence[int]) -> nn.Sequential:
    """A ReLU MLP `input_dim -> hidden_sizes... -> n_actions` (initialised from torch's RNG)."""
    layers: list[nn.Module] = []
    width = input_dim
    for hidden in hidden_sizes:
        layers += [nn.Linear(width, hidden), nn.ReLU()]
        width = hidden
    layers.append(nn.Linear(width, n_actions))
    return nn.Sequential(*layers)


def resolve_device(name: str) -> torch.device:
    """The torch device for a config's `device`, falling back to the CPU when CUDA is absent."""
    if name.startswith("cuda") and not torch.cuda.is_available():
        warnings.warn(f"device {name!r} asked for but CUDA is not available: using the CPU", stacklevel=3)
        return torch.device("cpu")
    return torch.device(name)


def check_fits(expected: Mapping[str, torch.Tensor], given: Mapping[str, object]) -> None:
    """Raise TransferError naming every tensor of `given` that is missing, extra or mis-shaped."""
    problems = [f"missing {k}" for k in expected if k not in given]
    problems += [f"unexpected {k}" for k in given if k not in expected]
    for key, tensor in expected.items():
        value = given.get(key)
        if value is None:
            continue
        if not isinstance(value, torch.Tensor):
            problems.append(f"{key} is a {type(value).__name__}, not a tensor")
        elif value.shape != tensor.shape:
            problems.append(f"{key} has shape {tuple(value.shape)}, this network needs {tuple(tensor.shape)}")
    if problems:
        raise TransferError("weights do not fit this network: " + "; ".join(problems))
