"""Shared helpers of the world tests: every domain, every novelty (with what it requires).

A uniquely named module (not conftest) so `from world_helpers import ...` cannot pick up
another test folder's conftest."""

from __future__ import annotations

import warnings
from pathlib import Path

import yaml

from kb_agent.world import load_novelty, make_env

ROOT = Path(__file__).resolve().parents[2]
DOMAINS = sorted(p.parent.name for p in (ROOT / "domains").glob("*/world.yaml"))
NOVELTIES = sorted(p.stem for p in (ROOT / "novelties").glob("*.yaml"))


def with_requirements(name: str) -> list[str]:
    """The novelty preceded by everything it requires, in order."""
    chain: list[str] = []
    for required in load_novelty(name).requires:
        chain += [n for n in with_requirements(required) if n not in chain]
    return [*chain, name]


# (domain, novelty stack) for every world the tests run on
CURRICULUM = ["axe_to_break", "dynamite", "fire"]
WORLDS = [(d, []) for d in DOMAINS] + [("pogostick", with_requirements(n)) for n in NOVELTIES] \
    + [("pogostick", CURRICULUM)]
WORLD_IDS = [d if not n else f"{d}+{'+'.join(n)}" for d, n in WORLDS]


def make(domain: str, novelties=(), **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return make_env(ROOT / "domains" / domain, novelties=list(novelties), **kwargs)


def executors(domain: str) -> dict[str, list[str]]:
    return yaml.safe_load((ROOT / "domains" / domain / "agent.yaml").read_text())["executors"]


def run_plan(env, plan, mapping, seed):
    """Carry out (operator, args) steps through env actions: (failed operator or None, info)."""
    _, info = env.reset(seed=seed)
    names = info["action_names"]
    for operator, args in plan:
        for template in mapping[operator]:
            _, _, terminated, _, info = env.step(names.index(template.format(**args)))
            if not info["action_effect"]:
                return operator, info
    return None, info


def novelty_env(tmp_path: Path, name: str, text: str, **kwargs):
    """The pogostick env with the novelty ``text`` written to ``tmp_path/<name>.yaml``."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return make_env("pogostick", [path], **kwargs)
