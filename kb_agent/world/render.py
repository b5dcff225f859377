"""Rendering: a text grid with a legend, a small RGB image, and episodes saved as GIF or PNG.

Glyphs and colours come from the world file's entity types. The agent is drawn as its
heading (^ > v <); an entity with a state (any of ``info["states"]``) is marked with `*` in text and a
red dot in the image.
"""

from __future__ import annotations

from pathlib import Path
import textwrap
from typing import TYPE_CHECKING, Sequence

import numpy as np

if TYPE_CHECKING:
    from kb_agent.world.env import GridWorldEnv

AGENT_GLYPHS = "^>v<"
CELL_PIXELS = 8
AGENT_COLOR = (20, 20, 20)
STATE_COLOR = (255, 60, 0)


def render_ansi(env: "GridWorldEnv") -> str:
    """The map as text (two characters a cell), then a legend and the agent's holdings."""
    state, world = env.state, env.world
    glyphs = [entity.glyph for entity in world.spec.entities.values()]
    width = env.geometry.width
    lines = []
    for row in range(env.geometry.height):
        cells = []
        for cell in range(row * width, (row + 1) * width):
            if cell == state.agent:
                cells.append(AGENT_GLYPHS[state.heading] + " ")
            else:
                cells.append(glyphs[state.grid[cell]] + ("*" if cell in state.cell_states else " "))
        lines.append("".join(cells).rstrip())
    legend = "  ".join(f"{glyph} {name}" for glyph, name in zip(glyphs, world.entity_names))
    lines.append(f"{legend}  {AGENT_GLYPHS} agent")
    lines.extend(_status_lines(env))
    return "\n".join(lines) + "\n"


def _status_lines(env: "GridWorldEnv") -> list[str]:
    state, world = env.state, env.world
    held = ", ".join(f"{name} {n}" for name, n in zip(world.item_names, state.inventory) if n) or "nothing"
    selected = world.item_names[state.selected] if state.selected >= 0 else "none"
    lines = [f"step {env.steps}/{env.max_steps}  inventory: {held}  selected: {selected}"]
    if state.cell_states:
        marked = sorted({f"{world.entity_names[state.grid[cell]]} {' '.join(names)}"
                         for cell, names in state.cell_states.items()})
        lines.append("* " + "; ".join(marked))
    return lines


def render_rgb(env: "GridWorldEnv") -> np.ndarray:
    """The map as a uint8 (height * 8, width * 8, 3) image."""
    state, geometry = env.state, env.geometry
    palette = np.array([entity.color for entity in env.world.spec.entities.values()], dtype=np.uint8)
    cells = palette[np.array(state.grid).reshape(geometry.height, geometry.width)]
    image = np.repeat(np.repeat(cells, CELL_PIXELS, axis=0), CELL_PIXELS, axis=1)
    for cell in state.cell_states:
        row, col = divmod(cell, geometry.width)
        _fill(image, row, col, 2, 6, 2, 6, STATE_COLOR)
    row, col = divmod(state.agent, geometry.width)
    _fill(image, row, col, 1, 7, 1, 7, AGENT_COLOR)
    nose = ((0, 2, 3, 5), (3, 5, 6, 8), (6, 8, 3, 5), (3, 5, 0, 2))[state.heading]
    _fill(image, row, col, *nose, (250, 250, 250))
    return image


def _fill(image: np.ndarray, row: int, col: int, top: int, bottom: int, left: int, right: int,
          color: tuple[int, int, int]) -> None:
    y, x = row * CELL_PIXELS, col * CELL_PIXELS
    image[y + top:y + bottom, x + left:x + right] = color


def save_episode(frames: Sequence[np.ndarray], path: str | Path, fps: int = 4, scale: int = 4,
                 captions: Sequence[str] | None = None,
                 legend: Sequence[tuple[str, tuple[int, int, int]]] = ()) -> Path:
    """Write rgb_array frames as an animated GIF (`.gif`) or a horizontal PNG strip (`.png`);
    each frame with its caption (lines of text) below it, and under all a ``legend`` of
    (name, colour) swatches, when given."""
    from PIL import Image

    path = Path(path)
    if not frames:
        raise ValueError("no frames to save")
    images = [Image.fromarray(np.asarray(frame, dtype=np.uint8)) for frame in frames]
    images = [im.resize((im.width * scale, im.height * scale), Image.NEAREST) for im in images]
    if captions is not None or legend:
        width = images[0].width
        texts = [_wrapped(text, width) for text in captions or [""] * len(images)]
        tallest = max(map(len, texts))  # one band height for all: a GIF's frames share one size
        rows = _swatch_rows(legend, width)
        images = [_annotated(im, lines + [""] * (tallest - len(lines)), rows) for im, lines in zip(images, texts)]
    if path.suffix.lower() == ".gif":
        images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    elif path.suffix.lower() == ".png":
        strip = Image.new("RGB", (sum(im.width for im in images) + 2 * (len(images) - 1), images[0].height),
                          (255, 255, 255))
        x = 0
        for im in images:
            strip.paste(im, (x, 0))
            x += im.width + 2
        strip.save(path)
    else:
        raise ValueError(f"expected a .gif or .png path, got {path}")
    return path


LINE_PIXELS, CHAR_PIXELS = 12, 6  # a text line's height and a character's width in PIL's default font
SWATCH_PIXELS = 9  # a legend square's side


def _wrapped(caption: str, width: int) -> list[str]:
    """The caption's lines, each wrapped to ``width`` pixels."""
    return [part for text in caption.splitlines() for part in textwrap.wrap(text, max(8, (width - 8) // CHAR_PIXELS))]


def _swatch_rows(legend: Sequence[tuple[str, tuple[int, int, int]]], width: int) -> list[list[tuple]]:
    """The legend's (x, name, colour) swatches, wrapped into rows of ``width`` pixels."""
    rows, x = [], 4
    for name, colour in legend:
        size = SWATCH_PIXELS + 4 + CHAR_PIXELS * len(name) + 10
        if not rows or (x + size > width and rows[-1]):
            rows.append([])
            x = 4
        rows[-1].append((x, name, colour))
        x += size
    return rows


def _annotated(image, lines: list[str], rows: list[list[tuple]]):
    """``image`` with the caption's ``lines`` and the legend's swatch ``rows`` on a white band below it."""
    from PIL import Image, ImageDraw

    line, swatch = LINE_PIXELS, SWATCH_PIXELS
    band = line * (len(lines) + len(rows)) + 6
    out = Image.new("RGB", (image.width, image.height + band), (255, 255, 255))
    out.paste(image, (0, 0))
    draw = ImageDraw.Draw(out)
    y = image.height + 3
    for text in lines:
        draw.text((4, y), text, fill=(0, 0, 0))
        y += line
    for row in rows:
        for x, name, colour in row:
            draw.rectangle((x, y + 1, x + swatch, y + 1 + swatch), fill=tuple(colour), outline=(0, 0, 0))
            draw.text((x + swatch + 4, y), name, fill=(0, 0, 0))
        y += line
    return out
