"""Grid geometry: cells, headings, neighbours, and the shortest path behind `approach`.

Cells are row-major indices; headings are 0 north, 1 east, 2 south, 3 west. Only free
space can be walked on.
"""

from __future__ import annotations


class Geometry:
    """Precomputed neighbours of a width x height map."""

    def __init__(self, width: int, height: int):
        self.width, self.height = width, height
        self.offsets = (-width, 1, width, -1)
        self.neighbours: list[tuple[tuple[int, int], ...]] = []
        for cell in range(width * height):
            row, col = divmod(cell, width)
            steps = ((row - 1, col), (row, col + 1), (row + 1, col), (row, col - 1))
            self.neighbours.append(tuple((h, r * width + c) for h, (r, c) in enumerate(steps)
                                         if 0 <= r < height and 0 <= c < width))

    def front(self, cell: int, heading: int) -> int:
        return cell + self.offsets[heading]

    def is_border(self, cell: int) -> bool:
        row, col = divmod(cell, self.width)
        return row in (0, self.height - 1) or col in (0, self.width - 1)

    def interior(self) -> list[int]:
        return [cell for cell in range(self.width * self.height) if not self.is_border(cell)]

    def nearest_beside(self, grid: list[int], start: int, target: int, free: int) -> tuple[int, int] | None:
        """Breadth-first search over free cells from `start` to the nearest cell beside an
        entity of type `target`: (that cell, heading towards the entity), or None."""
        visited = bytearray(len(grid))
        visited[start] = 1
        frontier = [start]
        neighbours = self.neighbours
        while frontier:
            reached = []
            for cell in frontier:
                for heading, other in neighbours[cell]:
                    kind = grid[other]
                    if kind == target:
                        return cell, heading
                    if kind == free and not visited[other]:
                        visited[other] = 1
                        reached.append(other)
            frontier = reached
        return None

    def reachable(self, grid: list[int], start: int, free: int) -> bytearray:
        """Marks of the free cells the agent at `start` can walk to (start included)."""
        marks = bytearray(len(grid))
        marks[start] = 1
        frontier = [start]
        while frontier:
            reached = []
            for cell in frontier:
                for _, other in self.neighbours[cell]:
                    if grid[other] == free and not marks[other]:
                        marks[other] = 1
                        reached.append(other)
            frontier = reached
        return marks
