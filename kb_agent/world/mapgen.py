"""Seeded map generation: border, entities at random free cells, the agent, `near` entities.

A map is redrawn (from the same random stream, so still deterministic) until every
counted entity can be reached, so the domain's plans work on every seed (a world where no
draw of ``MAX_ATTEMPTS`` manages it is refused, never kept with an unreachable entity); entities placed
`near` others (a ring of obstacles around a resource) may block on purpose and are placed last, with the
agent starting outside their rings.
"""

from __future__ import annotations

import numpy as np

from kb_agent.errors import KBAgentError
from kb_agent.world.compiled import CompiledWorld
from kb_agent.world.grid import Geometry

MAX_ATTEMPTS = 50


def generate_map(world: CompiledWorld, geometry: Geometry, rng: np.random.Generator,
                 counts: list[int], facing: int | None, strict: bool = True) -> tuple[list[int], int, int]:
    """A new map honouring `counts` (per entity type id) and the entity `facing` the agent
    as far as the map allows: (grid, agent cell, heading). ``strict``: the counts are the
    world file's own, so a map that cannot leave every entity reachable is refused; counts
    asked for in reset options are honoured as far as the map allows (the last draw)."""
    for _ in range(MAX_ATTEMPTS):
        grid, agent, heading, placed = _draw(world, geometry, rng, counts, facing)
        if _all_reachable(geometry, _opened(world, grid), agent, placed, world.free) and \
                _outside_rings(world, geometry, grid, agent, heading, facing):
            break
    else:
        if strict:
                raise KBAgentError(f"world {world.spec.name!r}: none of {MAX_ATTEMPTS} maps drawn leaves every entity "
                               "reachable by the agent; the map is too crowded: make it larger or hold fewer "
                               "entities")
    _place_near(world, geometry, grid, agent, heading, facing)
    return grid, agent, heading


def _draw(world, geometry, rng, counts, facing):
    size = geometry.width * geometry.height
    grid = [world.border if geometry.is_border(cell) else world.free for cell in range(size)]
    doorways = _split(world, geometry, grid, rng) if world.rooms > 1 else []
    kept = {c for cell in doorways for c in (cell - 1, cell, cell + 1)}  # doorways stay passable
    interior = [cell for cell in geometry.interior() if grid[cell] == world.free and cell not in kept]
    cells = [interior[i] for i in rng.permutation(len(interior))]
    heading = int(rng.integers(4))
    remaining = list(counts)
    agent, front = _place_agent(geometry, cells, heading, facing, world.border)
    placed = []
    if facing is not None and facing not in (world.free, world.border):
        grid[front] = facing
        remaining[facing] = max(remaining[facing] - 1, 0)
        placed.append(front)
    for kind, count in enumerate(remaining):
        for _ in range(min(count, len(cells))):
            cell = cells.pop()
            grid[cell] = kind
            placed.append(cell)
    for cell in doorways if world.doorway >= 0 else ():
        grid[cell] = world.doorway  # after the reachability check's view of them as open (below)
    return grid, agent, heading, placed


def _split(world, geometry, grid, rng) -> list[int]:
    """Walls (of the border's type) splitting the interior into ``world.rooms`` rooms side by
    side, each with one doorway at a seeded row, the cells beside it kept free so what stands
    in it can be reached from both rooms; the doorway cells."""
    width, height = geometry.width, geometry.height
    inner = width - 2 - (world.rooms - 1)
    columns = [1 + (k * inner) // world.rooms + (k - 1) for k in range(1, world.rooms)]
    doorways = []
    for col in columns:
        row = 1 + int(rng.integers(height - 2))
        for r in range(1, height - 1):
            grid[r * width + col] = world.border
        doorways.append(row * width + col)
        grid[doorways[-1]] = world.free
    return doorways


def _place_agent(geometry, cells, heading, facing, border):
    """Take the agent's cell (and the cell it faces, if that is asked for) out of `cells`."""
    if facing is None:
        return cells.pop(), None
    want_border = facing == border
    for i, cell in enumerate(cells):
        front = geometry.front(cell, heading)
        if geometry.is_border(front) == want_border:
            del cells[i]
            if front in cells:
                cells.remove(front)
            return cell, front
    raise AssertionError("every heading has interior cells beside the border and inside it")


def _opened(world, grid: list[int]) -> list[int]:
    """The grid with its doorways open (what the agent can reach once it removes what stands
    in them)."""
    return grid if world.doorway < 0 else [world.free if kind == world.doorway else kind for kind in grid]


def _all_reachable(geometry, grid, agent, placed, free) -> bool:
    marks = geometry.reachable(grid, agent, free)
    return all(any(marks[other] for _, other in geometry.neighbours[cell]) for cell in placed)


def _outside_rings(world, geometry, grid, agent, heading, facing) -> bool:
    """Neither the agent's cell nor a free cell it faces is beside an entity that `near`
    entities should ring (unless it was asked to face one): the ring would be open there."""
    anchors = [beside for _, beside in world.near if beside != facing]
    kept = [agent, geometry.front(agent, heading)] if facing == world.free else [agent]
    return not any(grid[other] in anchors for cell in kept for _, other in geometry.neighbours[cell])


def _place_near(world, geometry, grid, agent, heading, facing) -> None:
    """Fill every free cell beside each entity of a `near` type's anchor (never the agent's
    cell, nor the cell it was asked to face when that should be free)."""
    keep_free = {agent}
    if facing == world.free:
        keep_free.add(geometry.front(agent, heading))
    for kind, beside in world.near:
        for cell in range(len(grid)):
            if grid[cell] != beside:
                continue
            for _, other in geometry.neighbours[cell]:
                if grid[other] == world.free and other not in keep_free:
                    grid[other] = kind
