"""How far a point is from the nearest wall surface, on a precomputed grid, and
whether a gait cycle can meet a wall at all.

The simulator asks the second once per gait cycle; a lookup is a few list
indexings, far cheaper than a physics query. Each cell stores a lower bound valid for every point in the
cell: the distance from its centre minus half its diagonal (distance to a set
is 1-Lipschitz). Points off the grid get 0, i.e. "maybe near a wall".
"""

from __future__ import annotations

import math
from functools import lru_cache

from dogbot import robot
from dogbot.maze.freespace import cell_centres
from dogbot.maze.model import Maze
from dogbot.maze.shapes import wall_distance

MAX_CELLS = 200_000
"""Upper bound on the grid size; large mazes get coarser cells (a lower bound stays a lower bound)."""

MIN_CELL = 1.0
"""Finest cell side (cm)."""

FREE_MARGIN = 1.0
"""Extra distance (cm) a wall must keep beyond the robot's reach and the cycle's
step for a cycle to count as free: covers rounding and pymunk's contact tolerance."""


class ClearanceGrid:
    def __init__(self, maze: Maze) -> None:
        width, height = maze.width, maze.height
        cell = max(MIN_CELL, math.sqrt(width * height / MAX_CELLS))
        cols, rows = max(1, math.ceil(width / cell)), max(1, math.ceil(height / cell))
        gx, gy = cell_centres(rows, cols, cell, sparse=True)  # broadcast: the same distances, less work
        walls = maze.all_walls()
        surface = wall_distance(gx, gy, walls) - maze.wall_thickness / 2
        bound = surface - cell * math.sqrt(0.5)
        self.cell = cell
        self._inverse = 1.0 / cell
        self._cols, self._rows = cols, rows
        # Nested lists: indexing them from Python is several times faster than numpy scalars.
        self._rows_list: list[list[float]] = bound.tolist()

    def clearance(self, x: float, y: float) -> float:
        """A lower bound on the distance from (x, y) to every wall's surface (cm)."""
        if x < 0.0 or y < 0.0:
            return 0.0
        i, j = int(y * self._inverse), int(x * self._inverse)
        if i >= self._rows or j >= self._cols:
            return 0.0
        return self._rows_list[i][j]

    def cycle_is_free(self, x: float, y: float, heading: float, length: float, turn: float) -> bool:
        """Can no wall come within reach of the robot during a cycle of ``length``
        and ``turn`` from this pose? Each covering circle (robot.COVER_*) moves
        at most ``|length|`` with the centre plus ``|offset * turn|`` with the turn.
        Answering False is always safe (the cycle then goes through the solver)."""
        clearance = self.clearance
        centre = clearance(x, y)
        if centre <= robot.HALF_W:
            return False  # the hull is at a wall (the usual case for a False)
        margin = abs(length) + FREE_MARGIN
        if centre > robot.REACH + margin:
            return True  # one circle round everything is clear
        cos, sin = math.cos(heading), math.sin(heading)
        reach = robot.COVER_RADIUS + margin
        for offset in robot.COVER_CENTRES:
            if clearance(x + offset * cos, y + offset * sin) <= reach + abs(offset * turn):
                return False
        return True


@lru_cache(maxsize=16)  # a 4 x 4 maze of 70 cm cells: 78,400 cells, about 2.5 MB as lists
def clearance_grid(maze: Maze) -> ClearanceGrid:
    """The grid of ``maze``, built once per process for the mazes in use: a maze family's
    filter probes a maze and then the run or environment builds its own body there."""
    return ClearanceGrid(maze)
