"""The three shipped mazes: they load, are solvable within the episode budget, and have
the property section 5 of the paper asks of each."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest

from dogbot import robot
from dogbot.maze.freespace import geodesic_distance_field, occupancy, reachable
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Maze
from dogbot.maze.shapes import segment_distance

MAZES = Path(__file__).resolve().parents[2] / "mazes"
NAMES = ["maze1", "maze2", "maze3", "maze2-uturn"]
BUDGET_CM = 700  # 100 steps of 12 cm, less what the right drift and the turns cost


def shortest(maze: Maze) -> float:
    return geodesic_distance_field(maze).distance(maze.start.x, maze.start.y)


def stated_lengths(maze: Maze) -> list[int]:
    return [int(n) for n in re.findall(r"about (\d+) cm", maze.description)]


@pytest.mark.parametrize("name", NAMES)
def test_shipped_maze_loads_and_is_solvable(name: str) -> None:
    maze = load_maze(MAZES / f"{name}.yaml")
    assert maze.name == name
    assert reachable(maze)
    length = shortest(maze)
    assert length < BUDGET_CM
    # The description states the shortest path; it must match the maze as it is now.
    assert stated_lengths(maze)[0] == pytest.approx(length, abs=2)


@pytest.mark.parametrize("name", NAMES)
def test_the_robot_can_turn_round_all_along_the_path(name: str) -> None:
    """Every corridor on the way is wide enough for the robot to spin in place (its half
    diagonal plus the wall's half thickness), yet narrow enough that a body 60 cm across
    would not get through: the corridors are what guide a reactive program, and the
    second check shows the first one can tell."""
    maze = load_maze(MAZES / f"{name}.yaml")
    half_diagonal = math.hypot(robot.HALF_L, robot.HALF_W)
    assert reachable(maze, clearance=half_diagonal + maze.wall_thickness / 2)
    if not name.startswith("maze2"):  # the mazes 2 are the open ones
        assert not reachable(maze, clearance=30 + maze.wall_thickness / 2)


def crosses_a_wall(maze: Maze, x1: float, y1: float, x2: float, y2: float) -> bool:
    t = np.linspace(0, 1, 400)
    xs, ys = x1 + t * (x2 - x1), y1 + t * (y2 - y1)
    return any(bool((segment_distance(xs, ys, w) < maze.wall_thickness / 2).any()) for w in maze.walls)


def closed(maze: Maze, *walls: tuple[float, float, float, float]) -> Maze:
    """The maze with ``walls`` added, to close a gap."""
    return dataclasses.replace(maze, walls=maze.walls + walls)


def barrier_gaps(maze: Maze) -> tuple[tuple[float, float, float, float], tuple[float, float, float, float]]:
    """The walls that would close the gaps left and right of a maze 2's barrier (its first wall)."""
    x1, y, x2, _ = maze.walls[0]
    return (0.0, y, min(x1, x2), y), (max(x1, x2), y, maze.width, y)


def test_maze2_has_two_paths() -> None:
    """The short way is the left-hand gap; the right-hand aperture, the way a drifting
    reactive robot can take, is the second, longer path."""
    maze = load_maze(MAZES / "maze2.yaml")
    short = shortest(maze)
    left_gap, right_gap = barrier_gaps(maze)
    # Closing the right-hand aperture changes nothing: the shortest path is through the left gap.
    assert shortest(closed(maze, right_gap)) == pytest.approx(short, abs=2)
    # Closing the left-hand gap: the goal is still reachable, the long way round.
    the_long_way = closed(maze, left_gap)
    assert reachable(the_long_way)
    assert shortest(the_long_way) > short + 20
    # Closing both leaves no way at all: these are the only two paths.
    assert not reachable(closed(maze, left_gap, right_gap))


def no_farther_than_the_start(maze: Maze) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Free cells no farther from the goal centre (straight line) than the start, and the
    cells of the start and of the goal circle among them."""
    grid = occupancy(maze)
    gx, gy = grid.centres()
    s, g = maze.start, maze.goal
    near = np.hypot(gx - g.x, gy - g.y) <= math.hypot(s.x - g.x, s.y - g.y)
    return grid.free & near, grid.cells_near(s.x, s.y, grid.cell), grid.cells_near(g.x, g.y, g.radius)


def flood(allowed: np.ndarray, seed: np.ndarray) -> np.ndarray:
    reached = seed & allowed
    while True:
        grown = reached.copy()
        grown[1:] |= reached[:-1]
        grown[:-1] |= reached[1:]
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        grown &= allowed
        if np.array_equal(grown, reached):
            return reached
        reached = grown


def test_maze3_is_a_local_minimum() -> None:
    maze = load_maze(MAZES / "maze3.yaml")
    s, g = maze.start, maze.goal
    straight = math.hypot(g.x - s.x, g.y - s.y)
    assert crosses_a_wall(maze, s.x, s.y, g.x, g.y)
    assert shortest(maze) > 2 * straight
    # 25 cm straight ahead, toward the goal, cuts the straight-line distance by 25 cm but
    # the path left by less than a third of that: the lid is in the way.
    field = geodesic_distance_field(maze)
    ahead = field.distance(s.x, s.y + 25)
    assert math.hypot(g.x - s.x, g.y - s.y - 25) < straight - 24
    assert field.distance(s.x, s.y) - ahead < 8
    # The robot must first move away: staying within the start's straight-line distance of
    # the goal, it cannot get there.
    allowed, start, goal = no_farther_than_the_start(maze)
    assert start.any() and goal.any()
    assert not (flood(allowed, start) & goal).any()


def test_the_local_minimum_check_can_tell() -> None:
    """Maze 2's start can reach its goal without first moving away, through the right gap."""
    maze = load_maze(MAZES / "maze2.yaml")
    allowed, start, goal = no_farther_than_the_start(maze)
    assert (flood(allowed, start) & goal).any()


def test_maze2_uturn_has_two_paths_and_the_drifts_one_ends_round_the_fin() -> None:
    """The U-turn maze 2: two ways round the barrier into the goal's pocket. The one
    through the right-hand aperture (the drift's) is the shorter, and it leads under the
    fin's free end: closing that gap leaves the left-hand gap's way only."""
    maze = load_maze(MAZES / "maze2-uturn.yaml")
    short = shortest(maze)
    left_gap, right_gap = barrier_gaps(maze)
    assert shortest(closed(maze, left_gap)) == pytest.approx(short, abs=2)
    through_the_left_gap = shortest(closed(maze, right_gap))
    assert through_the_left_gap > short + 10
    assert stated_lengths(maze)[1] == pytest.approx(through_the_left_gap, abs=2)
    assert not reachable(closed(maze, left_gap, right_gap))
    fin_x, _, _, fin_end = maze.walls[1]
    under_the_fin = (fin_x, left_gap[1], fin_x, fin_end)
    assert shortest(closed(maze, under_the_fin)) == pytest.approx(through_the_left_gap, abs=2)


def test_maze1_is_one_path_through_its_u_turn() -> None:
    """Maze 1: one path; closing the U-turn round the bottom corridor's ceiling, or
    the middle corridor's right-hand end, leaves no way at all."""
    maze = load_maze(MAZES / "maze1.yaml")
    assert crosses_a_wall(maze, maze.start.x, maze.start.y, maze.goal.x, maze.goal.y)
    bottom, middle = maze.walls[0], maze.walls[1]
    u_turn = (0.0, bottom[1], min(bottom[0], bottom[2]), bottom[1])
    right_end = (max(middle[0], middle[2]), middle[1], maze.width, middle[1])
    for gap in (u_turn, right_end):
        assert not reachable(closed(maze, gap))
