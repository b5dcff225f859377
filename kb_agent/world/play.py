"""Playing a world by hand: the read-act-print loop of `kb-agent play DOMAIN_DIR`.

Each step prints the grid and the info the agent would get. Type an action name (or its
index), `?` for the action list, `reset`, or `quit`. `--actions "a; b; c"` plays a fixed
sequence and exits (handy in scripts and tests); `--record episode.gif` (or `.png`) saves
the episode's frames when it ends.
"""

from __future__ import annotations

import sys

from typing import TextIO

from kb_agent.world.env import GridWorldEnv
from kb_agent.world.render import render_rgb

INFO_SHOWN = ("facing", "selected", "world", "states", "action_effect", "reason", "is_success")


class Recorder:
    """Collects an rgb frame of the env each time the grid is shown."""

    def __init__(self, env: GridWorldEnv):
        self.env, self.images = env, []

    def capture(self) -> None:
        self.images.append(render_rgb(self.env))


def interact(env: GridWorldEnv, stdin: TextIO, out: TextIO, frames: Recorder | None = None) -> int:
    """The read-act-print loop until `quit` or end of input."""
    while True:
        out.write("action> ")
        out.flush()
        line = stdin.readline()
        command = line.strip()
        if not line or command in ("quit", "exit", "q"):
            return 0
        if command in ("?", "help"):
            out.write(", ".join(f"{i}:{name}" for i, name in enumerate(env.world.action_names)) + "\n")
        elif command == "reset":
            show(env, env.reset()[1], out, frames)
        elif command:
            play_one(env, command, out, frames)


def play_one(env: GridWorldEnv, command: str, out: TextIO, frames: Recorder | None = None) -> bool:
    """Take one action by name or index and print the result; False if it is unknown (said
    on stderr, with the diagnostics, not in the episode's output)."""
    names = env.world.action_names
    index = int(command) if command.isdigit() else (names.index(command) if command in names else None)
    if index is None or index >= len(names):
        sys.stderr.write(f"unknown action {command!r}; type ? for the list\n")
        return False
    _, reward, terminated, truncated, info = env.step(index)
    show(env, info, out, frames)
    out.write(f"{names[index]} -> reward {reward}, terminated {terminated}, truncated {truncated}\n")
    return True


def show(env: GridWorldEnv, info: dict, out: TextIO, frames: Recorder | None = None) -> None:
    """Print the grid and the info the agent gets (and record a frame)."""
    if frames is not None:
        frames.capture()
    out.write(env.render())
    held = {k: v for k, v in info["inventory"].items() if v}
    out.write(f"inventory {held}  " + "  ".join(f"{key} {info[key]!r}" for key in INFO_SHOWN) + "\n")
