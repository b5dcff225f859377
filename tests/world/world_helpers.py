"""Shared helpers of the world tests: every domain, every novelty (with what it requires, in
the world it patches), the trading domain's plan.

A uniquely named module (not conftest) so `from world_helpers import ...` cannot pick up
another test folder's conftest."""

from __future__ import annotations

import warnings
from pathlib import Path

import yaml

from kb_agent.world import load_novelty, make_env

ROOT = Path(__file__).resolve().parents[2]
DOMAINS = sorted(p.parent.name for p in (ROOT / "domains").glob("*/world.yaml"))
# every novelty file shipped: the shared ones and each domain's own (names are unique over all)
SOURCES = {p.stem: p for p in [*(ROOT / "novelties").glob("*.yaml"), *(ROOT / "domains").glob("*/novelties/*.yaml")]}
NOVELTIES = sorted(SOURCES)


def shipped_novelty(name: str):
    """The shipped novelty of a name, wherever it is kept."""
    return load_novelty(SOURCES[name])


def with_requirements(name: str) -> list[str]:
    """The novelty preceded by everything it requires, in order."""
    chain: list[str] = []
    for required in shipped_novelty(name).requires:
        chain += [n for n in with_requirements(required) if n not in chain]
    return [*chain, name]


# (domain, novelty stack) for every world the tests run on: each novelty in its own world
CURRICULUM = ["axe_to_break", "dynamite", "fire"]
WORLDS = [(d, []) for d in DOMAINS] + [(shipped_novelty(n).world, with_requirements(n)) for n in NOVELTIES] \
    + [("pogostick", CURRICULUM)]
WORLD_IDS = [d if not n else f"{d}+{'+'.join(n)}" for d, n in WORLDS]


# The plan ENHSP returned for domains/trading (tests/world/test_trading.py plans it again):
# a log, planks at the table, rubber from the trader, a second log, sticks and the pogo stick.
TABLE = "crafting_table"
TRADING_PLAN = [
    ("approach", {"from": "air", "to": "tree"}), ("break", {}),
    ("approach", {"from": "air", "to": TABLE}), ("craft_plank", {}),
    ("approach", {"from": TABLE, "to": "trader"}), ("trade", {}),
    ("approach", {"from": "trader", "to": TABLE}), ("approach", {"from": TABLE, "to": "tree"}), ("break", {}),
    ("approach", {"from": "air", "to": TABLE}), ("craft_plank", {}), ("craft_stick", {}),
    ("craft_pogo_stick", {}),
]


def make(domain: str, novelties=(), **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return make_env(ROOT / "domains" / domain, novelties=list(novelties), **kwargs)


def executors(domain: str) -> dict[str, list[str]]:
    return yaml.safe_load((ROOT / "domains" / domain / "agent.yaml").read_text())["executors"]


def run_plan(env, plan, mapping, seed):
    """Carry out (operator, args) steps through env actions: (failed operator or None, info)."""
    failed, info = run_plan_steps(env, plan, mapping, seed)
    return (None if failed is None else plan[failed][0]), info


def run_plan_steps(env, plan, mapping, seed):
    """As run_plan, with the index of the failed step in ``plan`` (or None)."""
    _, info = env.reset(seed=seed)
    for index, (operator, args) in enumerate(plan):
        info = carry_out(env, mapping, operator, args)
        if not info["action_effect"]:
            return index, info
    return None, info


def carry_out(env, mapping, operator, args) -> dict:
    """One plan step's env actions, up to the first without effect: the last info."""
    names = env.unwrapped.world.action_names
    for template in mapping[operator]:
        info = env.step(names.index(template.format(**args)))[-1]
        if not info["action_effect"]:
            break
    return info


def novelty_env(tmp_path: Path, name: str, text: str, **kwargs):
    """The pogostick env with the novelty ``text`` written to ``tmp_path/<name>.yaml``."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return make_env("pogostick", [path], **kwargs)
