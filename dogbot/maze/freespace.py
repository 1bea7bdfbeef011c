"""Free space for the robot's centre on a grid, reachability, and a geodesic distance field.

The robot's centre is free where it is at least ``CLEARANCE + wall_thickness/2``
from every wall's centre line (CLEARANCE is the hull's half width: the robot can
always turn to fit a gap that wide). Grid row ``i`` covers y in
``[i*cell, (i+1)*cell)``, column ``j`` covers x likewise; a cell is judged by
its centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from dogbot.maze.model import Maze
from dogbot.maze.shapes import wall_distance
from dogbot.robot import CLEARANCE

DEFAULT_CELL = 2.0
"""Grid cell side (cm)."""

BoolGrid = NDArray[np.bool_]
FloatGrid = NDArray[np.float64]


def required_clearance(maze: Maze) -> float:
    """How far the robot's centre must stay from a wall's centre line."""
    return CLEARANCE + maze.wall_thickness / 2


def cell_centres(rows: int, cols: int, cell: float, sparse: bool = False) -> tuple[FloatGrid, FloatGrid]:
    """The x and y of every centre of a grid of ``cell``-sided cells from the origin, row ``i``
    at y = (i + 0.5) * cell; ``sparse``: a row of xs and a column of ys, which broadcast to the
    grid (elementwise work on them takes fewer full-grid passes)."""
    xs = (np.arange(cols) + 0.5) * cell
    ys = (np.arange(rows) + 0.5) * cell
    gx, gy = np.meshgrid(xs, ys, sparse=sparse)
    return gx, gy


@dataclass(frozen=True)
class Occupancy:
    """Which grid cells the robot's centre may occupy."""

    cell: float
    free: BoolGrid  # shape (rows = y, columns = x)

    def centres(self, sparse: bool = False) -> tuple[FloatGrid, FloatGrid]:
        """The x and y of every cell centre (``cell_centres``)."""
        rows, cols = self.free.shape
        return cell_centres(rows, cols, self.cell, sparse)

    def cells_near(self, x: float, y: float, radius: float) -> BoolGrid:
        """Free cells whose centre is within ``radius`` of (x, y)."""
        gx, gy = self.centres(sparse=True)
        return self.free & (np.hypot(gx - x, gy - y) <= radius)


def occupancy(maze: Maze, cell: float = DEFAULT_CELL, clearance: float | None = None) -> Occupancy:
    """The free-space grid of ``maze``; ``clearance`` defaults to required_clearance(maze)."""
    if clearance is None:
        clearance = required_clearance(maze)
    cols, rows = max(1, math.ceil(maze.width / cell)), max(1, math.ceil(maze.height / cell))
    grid = Occupancy(cell, np.zeros((rows, cols), dtype=bool))
    gx, gy = grid.centres(sparse=True)
    inside = (gx < maze.width) & (gy < maze.height)  # the last column may overhang a bound
    free = inside & (wall_distance(gx, gy, maze.all_walls()) >= clearance)
    return Occupancy(cell, free)


def goal_cells(maze: Maze, grid: Occupancy) -> BoolGrid:
    goal = maze.goal
    # A goal smaller than a cell still gets the cell its centre is in.
    return grid.cells_near(goal.x, goal.y, max(goal.radius, grid.cell * math.sqrt(0.5)))


class _Padded:
    """A grid inside a ``pad``-cell frame of ``fill``, so that each shifted copy of it
    (|di|, |dj| <= pad) is a view, not a new array: the relaxation loops below take
    thousands of them per maze."""

    def __init__(self, core: NDArray[np.generic], fill: object, pad: int) -> None:
        rows, cols = core.shape
        self._frame = np.full((rows + 2 * pad, cols + 2 * pad), fill, dtype=core.dtype)
        self._pad, self._rows, self._cols = pad, rows, cols
        self.core = self._frame[pad : pad + rows, pad : pad + cols]
        self.core[...] = core

    def shifted(self, di: int, dj: int) -> NDArray[np.generic]:
        """``out[i, j] = core[i - di, j - dj]``, ``fill`` off the grid (a view: read it, do not write it)."""
        i, j = self._pad - di, self._pad - dj
        return self._frame[i : i + self._rows, j : j + self._cols]


def _shift(a: NDArray[np.generic], di: int, dj: int, fill: object) -> NDArray[np.generic]:
    """``out[i, j] = a[i - di, j - dj]``, with ``fill`` where that falls off the grid (once per move)."""
    return _Padded(a, fill, max(abs(di), abs(dj))).shifted(di, dj)


def reachable(maze: Maze, cell: float = DEFAULT_CELL, clearance: float | None = None) -> bool:
    """Can the robot's centre get from the start into the goal circle through free space?

    A 4-connected flood fill from the free cells within one cell of the start
    (the start itself may sit a fraction of a cell from the clearance limit).
    A larger ``clearance`` asks whether a wider body would get through.
    """
    grid = occupancy(maze, cell, clearance)
    goal = goal_cells(maze, grid)
    reached = _Padded(grid.cells_near(maze.start.x, maze.start.y, cell), False, 1)
    while True:
        if (reached.core & goal).any():
            return True
        grown = reached.core.copy()
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            grown |= reached.shifted(di, dj)
        grown &= grid.free
        if np.array_equal(grown, reached.core):
            return False
        reached.core[...] = grown


# Moves of the distance relaxation: the 8 neighbours plus the 8 knight moves, whose
# angles cut the worst-case overestimate of a grid path from 8 % to under 3 %.
_MOVES = [(di, dj) for di in range(-2, 3) for dj in range(-2, 3) if (di, dj) != (0, 0) and math.gcd(di, dj) == 1]
_REACH = max(max(abs(di), abs(dj)) for di, dj in _MOVES)
"""How many cells one move spans: a change reaches that far in a round."""


def _swept(di: int, dj: int) -> list[tuple[int, int]]:
    """Offsets from the source of the cells a move passes between, besides its two ends."""
    if abs(di) == 2:
        return [(di // 2, 0), (di // 2, dj)]
    if abs(dj) == 2:
        return [(0, dj // 2), (di, dj // 2)]
    if di and dj:
        return [(di, 0), (0, dj)]
    return []


def _move_cost(free: BoolGrid, di: int, dj: int, length: float) -> FloatGrid:
    """Per target cell, the cost of arriving by move (di, dj): its length, or inf when the
    source or a cell the move sweeps over is not free (no cutting corners)."""
    ok = free & _shift(free, di, dj, False)
    for a, b in _swept(di, dj):
        # That cell is at target - (di - a, dj - b).
        ok &= _shift(free, di - a, dj - b, False)
    return np.where(ok, length, np.inf)


@dataclass(frozen=True, eq=False)
class DistanceField:
    """Geodesic distance (cm) from every free cell to the goal centre, through free space.

    ``values`` is inf where the goal cannot be reached. ``distance(x, y)`` is a
    scalar lookup cheap enough to call at every simulator step.
    """

    cell: float
    values: FloatGrid

    def __post_init__(self) -> None:
        # Plain Python floats: indexing a list is several times faster than a numpy scalar.
        object.__setattr__(self, "_flat", self.values.ravel().tolist())

    def distance(self, x: float, y: float) -> float:
        """Bilinear interpolation between the four nearest cell centres, skipping unreachable ones."""
        rows, cols = self.values.shape
        fx, fy = x / self.cell - 0.5, y / self.cell - 0.5
        j0 = min(max(int(math.floor(fx)), 0), max(cols - 2, 0))
        i0 = min(max(int(math.floor(fy)), 0), max(rows - 2, 0))
        tx, ty = min(max(fx - j0, 0.0), 1.0), min(max(fy - i0, 0.0), 1.0)
        j1, i1 = min(j0 + 1, cols - 1), min(i0 + 1, rows - 1)
        flat: list[float] = self._flat  # type: ignore[attr-defined]
        total = weight = 0.0
        for i, j, w in ((i0, j0, (1 - tx) * (1 - ty)), (i0, j1, tx * (1 - ty)), (i1, j0, (1 - tx) * ty), (i1, j1, tx * ty)):
            value = flat[i * cols + j]
            if w > 0.0 and value != math.inf:
                total += w * value
                weight += w
        return total / weight if weight > 0.0 else math.inf


@lru_cache(maxsize=32)
def geodesic_distance_field(maze: Maze, cell: float = DEFAULT_CELL) -> DistanceField:
    """The geodesic distance field of ``maze`` (cached per maze and cell size).

    Free space here is one cell more generous than ``occupancy``'s, so that every
    point the robot's centre can really be at has reachable cells around it for
    the lookup. Seeds: the free cells inside the goal circle, at their straight-line
    distance from the goal centre; then a vectorised Bellman-Ford relaxation over
    the 16 moves until nothing changes.

    Each round relaxes only the window round the cells the last round changed (a
    cell whose sources did not change cannot improve). The box round a maze's wave
    front is often much smaller than the maze: on the generalist family's mazes this
    takes about a third less time than relaxing the whole grid. The result is the
    same to the bit, since with positive move lengths the relaxation has one fixed
    point, whatever order reaches it.
    """
    grid = occupancy(maze, cell, clearance=required_clearance(maze) - cell)
    goal = goal_cells(maze, grid)
    gx, gy = grid.centres(sparse=True)
    dist = _Padded(np.where(goal, np.hypot(gx - maze.goal.x, gy - maze.goal.y), np.inf), np.inf, _REACH)
    costs = [(di, dj, _move_cost(grid.free, di, dj, cell * math.hypot(di, dj))) for di, dj in _MOVES]
    changed = goal.copy()
    while (window := _window_round(changed)) is not None:
        current = dist.core[window]
        relaxed = current.copy()
        arrival = np.empty_like(relaxed)
        for di, dj, cost in costs:
            np.add(dist.shifted(di, dj)[window], cost[window], out=arrival)
            np.minimum(relaxed, arrival, out=relaxed)
        changed[...] = False
        changed[window] = relaxed != current
        current[...] = relaxed
    return DistanceField(cell, dist.core.copy())


def _window_round(changed: BoolGrid) -> tuple[slice, slice] | None:
    """The cells a change in ``changed`` can improve next round: its bounding box grown
    by one move's reach (None when nothing changed)."""
    rows = np.flatnonzero(changed.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(changed.any(axis=0))
    height, width = changed.shape
    return (slice(max(rows[0] - _REACH, 0), min(rows[-1] + _REACH + 1, height)),
            slice(max(cols[0] - _REACH, 0), min(cols[-1] + _REACH + 1, width)))
