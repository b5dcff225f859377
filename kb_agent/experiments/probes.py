"""Probes: a fresh agent loaded from a KB folder a run wrote, evaluated with learning off in
some stage's world. Nothing a probe sees reaches the agent that learns (another agent,
another env), so probing changes no run.

- jump-start: the KB a stage began with, on that stage's evaluation maps (what the agent
  carries into the novelty);
- forgetting: the KB at the end of the curriculum, on each earlier stage's evaluation maps
  (whether what it learned since still fits the worlds it has left);
- an episode's film: the KB a stage ended with, on that stage's first evaluation map, drawn
  step by step as a GIF for the report;
- refused maps: a KB on the maps where an env action does nothing at the start, the rare
  geometries its executors' first tries fall short on (a few in a hundred maps,
  docs/decisions/evidence.md), which 100 evaluation maps hold a handful of
  (``kb-agent bench refused``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import gymnasium as gym

from kb_agent import seeds
from kb_agent.agent import agent_class
from kb_agent.files import read_json, write_text

if TYPE_CHECKING:
    from kb_agent.experiments.curriculum import Curriculum
    from kb_agent.experiments.runner import RunConfig

FORGETTING = "forgetting.json"


def probe_success(kb_dir: Path, env, index: int, config: RunConfig, planner) -> float:
    """The success rate, learning off, of a fresh agent loaded from ``kb_dir`` on the
    evaluation maps of stage ``index``."""
    maps = [seeds.evaluation_episode(config.seed, index, k) for k in range(config.eval_episodes)]
    return probe_maps(kb_dir, env, maps, config, planner) / config.eval_episodes


def refused_maps(env, action: str, count: int, scan: int = 100_000) -> list[int]:
    """The first ``count`` maps of the probes' stream on which ``action``, taken at the start,
    does nothing (the world's ``action_effect``); an error where fewer are met in ``scan``."""
    from kb_agent.errors import KBAgentError

    found = []
    for k in range(scan):
        _, info = env.reset(seed=seeds.PROBE + k)
        if action not in info["action_names"]:
            raise KBAgentError(f"the world has no action {action!r}; its actions: {', '.join(info['action_names'])}")
        if not env.step(info["action_names"].index(action))[4]["action_effect"]:
            found.append(seeds.PROBE + k)
            if len(found) == count:
                return found
    raise KBAgentError(f"{action!r} did something at the start of all but {len(found)} of {scan:,} maps "
                       f"({count} wanted)")


def probe_maps(kb_dir: Path, env, maps: list[int], config: RunConfig, planner) -> int:
    """How many of ``maps`` a fresh agent loaded from ``kb_dir`` reaches the goal on, learning off."""
    probe = _probe(kb_dir, config, planner)
    return sum(probe.run_episode(env, seed=seed, learn=False).success for seed in maps)


def _probe(kb_dir: Path, config: RunConfig, planner):
    """A fresh agent of the run's method and settings, loaded from ``kb_dir``."""
    return agent_class(config.method).from_domain(kb_dir, method=config.method, budget=config.learning_budget(),
                                                  planner=planner, seed=config.seed, max_steps=config.max_steps)


EPISODE_GIF = "episode.gif"


class _Filmed(gym.Wrapper):
    """Keeps a frame of the map after the reset and after every step, each with its caption
    (the step, the action, what is selected and carried) from the documented info fields."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.frames: list = []
        self.captions: list[str] = []

    def reset(self, **kwargs):
        out = self.env.reset(**kwargs)
        self.frames, self.captions, self._names = [self.env.render()], [_caption("start", out[1])], out[1]["action_names"]
        self.present = _shown(out[1])  # the kinds of things the map showed, by the documented counts
        return out

    def step(self, action):
        out = self.env.step(action)
        self.frames.append(self.env.render())
        self.captions.append(_caption(f"{len(self.frames) - 1}: {self._names[int(action)]}", out[4]))
        self.present |= _shown(out[4])
        return out


def _shown(info: dict) -> set[str]:
    return {name for name, n in info.get("world", {}).items() if n}


def _caption(head: str, info: dict) -> str:
    carried = ", ".join(f"{item} {n}" for item, n in info.get("inventory", {}).items() if n)
    held = info.get("selected") or "-"
    return f"{head}\nholding {held}; carrying {carried or 'nothing'}"


def _legend(env) -> list[tuple[str, tuple[int, int, int]]]:
    """The agent and each kind of thing the filmed maps showed, with its colour (the world file's)."""
    from kb_agent.world.render import AGENT_COLOR

    world = env.unwrapped.world
    names = [name for name in world.entity_names if name in env.present]
    return [("agent", AGENT_COLOR), *((name, tuple(world.spec.entities[name].color)) for name in names)]


def film_episode(kb_dir: Path, domain: Path, novelties: list[str], index: int, config: RunConfig,
                 planner, path: Path) -> bool:
    """The KB of ``kb_dir`` on stage ``index``'s first evaluation map, learning off, saved as a
    GIF at ``path``; whether the episode reached the goal."""
    from kb_agent.world import make_env
    from kb_agent.world.render import save_episode

    env = _Filmed(make_env(domain, novelties, render_mode="rgb_array", max_steps=config.max_steps))
    success = _probe(kb_dir, config, planner).run_episode(env, seed=seeds.evaluation_episode(config.seed, index, 0), learn=False).success
    save_episode(env.frames, path, fps=6, scale=3, captions=env.captions, legend=_legend(env))
    return success


def measure_forgetting(run_dir: Path, final_dir: Path, curriculum: Curriculum, config: RunConfig,
                       planner) -> dict[str, float]:
    """Success in each earlier stage's world of the KB the curriculum ended with, kept in the
    run directory (measured once: a resumed run reads it back)."""
    from kb_agent.world import make_env

    path = run_dir / FORGETTING
    if path.is_file():
        return read_json(path)
    domain = curriculum.domain_dir()
    rates = {f"{index:02d}_{stage.label}": probe_success(
                 final_dir, make_env(domain, curriculum.novelties_at(index), max_steps=config.max_steps),
                 index, config, planner)
             for index, stage in enumerate(curriculum.stages[:-1])}
    write_text(path, json.dumps(rates, indent=2) + "\n")
    return rates


def read_forgetting(run_dir: Path) -> dict[str, float] | None:
    path = run_dir / FORGETTING
    return read_json(path) if path.is_file() else None
