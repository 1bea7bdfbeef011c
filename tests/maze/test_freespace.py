"""Free space, reachability and the geodesic distance field."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from dogbot.maze.family import MazeFamily
from dogbot.maze.freespace import (
    _MOVES,
    _move_cost,
    _shift,
    geodesic_distance_field,
    goal_cells,
    occupancy,
    reachable,
    required_clearance,
)
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Goal, Maze, Wall
from dogbot.robot import Pose

MAZES = Path(__file__).resolve().parents[2] / "mazes"


def make(walls: tuple[Wall, ...] = (), start: tuple[float, float] = (50, 50), goal: tuple[float, float] = (250, 250), size: float = 300) -> Maze:
    return Maze("t", "", size, size, walls, Pose(start[0], start[1], 0.0), Goal(goal[0], goal[1], 20.0))


def test_free_cells_keep_the_clearance() -> None:
    maze = make(walls=((150.0, 0.0, 150.0, 200.0),))
    grid = occupancy(maze)
    gx, gy = grid.centres()
    need = required_clearance(maze)
    # Free cells near the wall are exactly those at least `need` from its centre line.
    near = np.abs(gx - 150) < 30
    dist = np.where(gy <= 200, np.abs(gx - 150), np.hypot(gx - 150, gy - 200))
    expected = (dist >= need) & (gx >= need) & (gy >= need) & (300 - gx >= need) & (300 - gy >= need)
    assert np.array_equal(grid.free[near], expected[near])
    assert grid.free.shape == (150, 150)


def test_geodesic_matches_straight_line_in_open_space() -> None:
    maze = make()
    field = geodesic_distance_field(maze)
    rng = np.random.default_rng(1)
    for x, y in rng.uniform(30, 270, size=(50, 2)):
        straight = math.hypot(x - maze.goal.x, y - maze.goal.y)
        # 16-neighbour grid paths overestimate by under 3 %, plus a cell of discretisation.
        assert straight - 2 <= field.distance(x, y) <= straight * 1.03 + 2


def test_geodesic_goes_round_a_wall() -> None:
    # Start and goal either side of a wall hanging from the bottom; the way is over its top end.
    maze = make(walls=((150.0, 0.0, 150.0, 200.0),), start=(75, 100), goal=(225, 100))
    field = geodesic_distance_field(maze)
    straight = 150.0
    # The path must cross x = 150 above the wall's end plus the clearance (one cell of slack).
    lowest = 200 + required_clearance(maze) - 2
    detour = 2 * math.hypot(75, lowest - 100)
    assert detour - 2 <= field.distance(75, 100) <= detour * 1.04
    assert field.distance(75, 100) > 1.7 * straight


def test_distance_is_smooth_enough_for_a_fitness() -> None:
    """Moving 1 cm changes the geodesic distance by about 1 cm at most (no jumps)."""
    maze = make(walls=((150.0, 0.0, 150.0, 200.0),))
    field = geodesic_distance_field(maze)
    xs = np.arange(20.0, 130.0, 1.0)
    values = np.array([field.distance(x, 120.0) for x in xs])
    assert np.isfinite(values).all()
    assert np.abs(np.diff(values)).max() <= 1.1


def test_sealed_goal_is_unreachable_and_infinitely_far() -> None:
    box = ((200.0, 200.0, 300.0, 200.0), (200.0, 200.0, 200.0, 300.0))
    maze = make(walls=box)
    assert not reachable(maze)
    field = geodesic_distance_field(maze)
    assert field.distance(50, 50) == math.inf
    assert field.distance(250, 250) == pytest.approx(0, abs=1.5)


def test_field_is_cached_per_maze() -> None:
    # Speed is measured in benchmarks/bench_freespace.py, not asserted here.
    maze = make(walls=((100.0, 0.0, 100.0, 220.0), (200.0, 300.0, 200.0, 80.0)), size=360)
    field = geodesic_distance_field(maze)
    assert geodesic_distance_field(maze) is field
    assert geodesic_distance_field(maze, cell=4.0) is not field


def _relaxed_everywhere(maze: Maze, cell: float = 2.0) -> np.ndarray:
    """The field by relaxing every cell in every round until nothing changes: the plain
    Bellman-Ford that geodesic_distance_field's windowed rounds must equal."""
    grid = occupancy(maze, cell, clearance=required_clearance(maze) - cell)
    gx, gy = grid.centres()
    dist = np.where(goal_cells(maze, grid), np.hypot(gx - maze.goal.x, gy - maze.goal.y), np.inf)
    costs = [(di, dj, _move_cost(grid.free, di, dj, cell * math.hypot(di, dj))) for di, dj in _MOVES]
    while True:
        relaxed = dist.copy()
        for di, dj, cost in costs:
            relaxed = np.minimum(relaxed, _shift(dist, di, dj, np.inf) + cost)
        if np.array_equal(relaxed, dist):
            return dist
        dist = relaxed


FAMILY = MazeFamily(cols=[2, 4], rows=[2, 4], cell=70, train=[0, 99], test=[100, 199])


@pytest.mark.parametrize("maze", [*(f"generated {seed}" for seed in (0, 1, 2, 3, 7)), "maze3"])
def test_windowed_relaxation_is_the_plain_one_to_the_bit(maze: str) -> None:
    # A window that misses cells a change can improve stops the wave there (a window
    # of only the changed cells leaves most of the maze at inf); and every fitness
    # and step limit would move with a field off in its last digits.
    built = FAMILY.maze(int(maze.split()[1])) if maze.startswith("generated") else load_maze(MAZES / f"{maze}.yaml")
    assert np.array_equal(geodesic_distance_field.__wrapped__(built).values, _relaxed_everywhere(built))
