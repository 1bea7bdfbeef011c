"""The maze's referee judges a pose as the simulator judges its own."""

from pathlib import Path

import numpy as np
import pytest

from dogbot.maze.freespace import geodesic_distance_field
from dogbot.maze.loader import load_maze
from dogbot.maze.referee import MazeReferee
from dogbot.maze.shapes import segments_distance
from dogbot.sim.simulator import MazeSim

MAZES = Path(__file__).resolve().parents[2] / "mazes"


@pytest.mark.parametrize("name", ["maze1", "maze2", "maze3"])
def test_goal_terms_match_the_simulators_at_random_points(name: str) -> None:
    maze = load_maze(MAZES / f"{name}.yaml")
    distance = geodesic_distance_field(maze).distance
    sim, referee = MazeSim(maze, distance=distance), MazeReferee(maze, distance)
    sim.reset(0)
    rng = np.random.default_rng(1)
    blocked = 0
    for x, y in zip(rng.uniform(0, maze.width, 400), rng.uniform(0, maze.height, 400)):
        sim.body.position = (x, y)
        sim.observe()  # the simulator's goal queries read the pose it last observed
        referee.place(x, y)
        assert (referee.distance_to_goal(), referee.goal_reached(), referee.obstacle_to_goal()) == (
            sim.distance_to_goal(), sim.goal_reached(), sim.obstacle_to_goal()), (x, y)
        blocked += referee.obstacle_to_goal()
    assert 0 < blocked < 400  # both answers occur


def test_segments_distance() -> None:
    assert segments_distance((0, 0, 2, 2), (0, 2, 2, 0)) == 0.0  # crossing
    assert segments_distance((0, 0, 1, 0), (2, -1, 2, 1)) == 1.0  # an end to the other's middle
    assert segments_distance((0, 0, 1, 0), (4, 4, 6, 4)) == pytest.approx(5.0)  # end to end
