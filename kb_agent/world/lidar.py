"""LiDAR-like beams: per beam and entity type, the distance to the nearest entity of that type.

Eight beams leave the agent's cell every pi/4; beam k points k * 45 degrees clockwise from
the heading (0 ahead, 2 right, 4 behind, 6 left). A beam runs to the map edge and sees
through everything; its reading for an entity type is the step count (1 = adjacent,
diagonal steps count 1) to the nearest cell of that type on it, 0 when there is none.

Speed: each cell's eight beam cell lists are precomputed; the scan for a (cell, heading) is
cached until the map changes, since an agent revisits cells far more often than it changes
the map.
"""

from __future__ import annotations

import numpy as np

N_BEAMS = 8
# absolute beam directions as (row, column) steps, clockwise from north
DIRECTIONS = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


def beam_cells(width: int, height: int) -> list[tuple[tuple[int, ...], ...]]:
    """For every cell, the cells along each absolute beam, nearest first."""
    beams = []
    for cell in range(width * height):
        row, col = divmod(cell, width)
        per_direction = []
        for d_row, d_col in DIRECTIONS:
            cells, r, c = [], row + d_row, col + d_col
            while 0 <= r < height and 0 <= c < width:
                cells.append(r * width + c)
                r, c = r + d_row, c + d_col
            per_direction.append(tuple(cells))
        beams.append(tuple(per_direction))
    return beams


class Lidar:
    """Scans a grid of entity type ids; `invalidate()` after any change to the grid."""

    def __init__(self, width: int, height: int, n_types: int):
        self.n_types = n_types
        self.max_range = max(width, height) - 1
        self._beams = beam_cells(width, height)
        self._cache: dict[int, np.ndarray] = {}

    def invalidate(self) -> None:
        self._cache.clear()

    def scan(self, grid: list[int], cell: int, heading: int) -> np.ndarray:
        """The (8, n_types) float32 readings; a fresh array the caller may keep."""
        key = cell * 4 + heading
        cached = self._cache.get(key)
        if cached is None:
            cached = self._cache[key] = self._compute(grid, cell, heading)
        return cached.copy()

    def _compute(self, grid: list[int], cell: int, heading: int) -> np.ndarray:
        beams = self._beams[cell]
        rows = []
        for k in range(N_BEAMS):
            row = [0] * self.n_types
            for step, other in enumerate(beams[(2 * heading + k) % N_BEAMS], 1):
                kind = grid[other]
                if not row[kind]:
                    row[kind] = step
            rows.append(row)
        return np.array(rows, dtype=np.float32)
