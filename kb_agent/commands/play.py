"""`kb-agent play DOMAIN_DIR`: step through a world by typing action names (see :mod:`kb_agent.world.play`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kb_agent.commands._args import add_novelty_argument, at_least
from kb_agent.errors import KBAgentError, SourceError

RECORDINGS = (".gif", ".png")  # what kb_agent.world.render.save_episode writes


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("domain_dir", metavar="DOMAIN_DIR", help="domain folder with a world.yaml")
    add_novelty_argument(parser, "novelty name or file, applied in order (repeatable)", default=[])
    parser.add_argument("--seed", type=at_least(0), default=0, help="map seed (default 0)")
    parser.add_argument("--max-steps", type=at_least(1), default=None, help="step limit (default: the world's)")
    parser.add_argument("--actions", default=None, help="play these ';'-separated actions and exit")
    parser.add_argument("--record", default=None, metavar="PATH",
                        help="save the episode as an animated .gif or a .png strip")


def run(args: argparse.Namespace) -> int:
    from kb_agent.world import make_env
    from kb_agent.world.play import Recorder, interact, play_one, show
    from kb_agent.world.render import save_episode

    if args.record is not None:  # checked before the episode is played, not after
        record = Path(args.record)
        if record.suffix.lower() not in RECORDINGS:
            raise SourceError("--record: expected a .gif or a .png file to save the episode in", file=args.record)
        if not record.parent.is_dir():
            raise SourceError("--record: no such folder to save the episode in", file=str(record.parent))
    env = make_env(args.domain_dir, novelties=args.novelty, render_mode="ansi",
                   max_steps=args.max_steps, seed=args.seed)
    if args.actions is not None:
        names = [a.strip() for a in args.actions.split(";") if a.strip()]
        _check_actions(names, env.world.action_names)
    _, info = env.reset(seed=args.seed)
    frames = Recorder(env) if args.record else None
    show(env, info, sys.stdout, frames)
    if args.actions is None:
        code = interact(env, sys.stdin, sys.stdout, frames)
    else:
        code = 0 if all(play_one(env, name, sys.stdout, frames) for name in names) else 2
    if frames is not None:
        print(f"episode saved to {save_episode(frames.images, args.record)}")
    return code


def _check_actions(given: list[str], names: list[str]) -> None:
    """Every ``--actions`` entry is an action name or index of the world, or none is played."""
    for command in given:
        if command not in names and not (command.isdigit() and int(command) < len(names)):
            raise KBAgentError(f"--actions: unknown action {command!r}; the world's actions are {', '.join(names)}")
