"""10,000 random actions in each shipped maze: the robot never enters a wall or leaves the bounds."""

import math
from pathlib import Path

import numpy as np
import pytest

from dogbot import robot
from dogbot.maze.loader import load_maze
from dogbot.maze.shapes import point_distance
from dogbot.sim.gait import SHIPPED_GAIT
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import ACTIONS

MAZES = sorted((Path(__file__).resolve().parents[2] / "mazes").glob("maze*.yaml"))
SLOP = 0.5  # cm of contact penetration tolerated (pymunk's collision slop is 0.1)


def hull_corners(x, y, heading):
    c, s = math.cos(heading), math.sin(heading)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in robot.HULL]


@pytest.mark.parametrize("maze_file", MAZES, ids=lambda p: p.stem)
def test_random_walk_stays_in_free_space(maze_file):
    maze = load_maze(maze_file)
    sim = MazeSim(maze, SHIPPED_GAIT)
    sim.reset(2024)
    actions = np.random.default_rng(1).integers(0, 4, 10_000)
    radius = maze.wall_thickness / 2
    for action in actions:
        obs = sim.step(ACTIONS[action])
        # Every hull corner stays inside the bounds...
        for cx, cy in hull_corners(obs.x, obs.y, obs.heading):
            assert -SLOP <= cx <= maze.width + SLOP and -SLOP <= cy <= maze.height + SLOP
        # ...and the centre keeps at least half the body's width from every wall's face.
        for wall in maze.walls:
            assert point_distance(obs.x, obs.y, wall) >= robot.HALF_W + radius - SLOP
