"""The maze's referee for a body whose pose is known: the goal terms from plane geometry.

A body that is its own referee (``MazeSim``, the MuJoCo twin's ``MazeTwin``)
is one of these, and tells it where the robot's centre is (``place``) each
time it observes; the terms are computed from the maze alone:

- ``distance_to_goal``: the config's distance function (e.g. the geodesic
  field of ``freespace``), else the straight-line distance to the goal centre;
- ``goal_reached``: the centre within the goal's radius;
- ``obstacle_to_goal``: the straight line to the goal centre comes within half
  a wall's thickness of a wall's centre line. The simulator asks its pymunk
  space the same question (its walls are segments that thick) and overrides
  this; the tests hold the two answers equal.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from dogbot.maze.model import Maze
from dogbot.maze.shapes import segments_distance

DistanceFn = Callable[[float, float], float]


class MazeReferee:
    """The goal terms at the last ``place``d position (at first the maze's start)."""

    def __init__(self, maze: Maze, distance: DistanceFn | None = None) -> None:
        self.maze = maze
        self._distance = distance
        self._walls = maze.all_walls()
        self._xy = (maze.start.x, maze.start.y)

    def place(self, x: float, y: float) -> None:
        """Where the robot's centre is now (cm)."""
        self._xy = (x, y)

    def distance_to_goal(self) -> float:
        x, y = self._xy
        if self._distance is not None:
            return self._distance(x, y)
        goal = self.maze.goal
        return math.hypot(goal.x - x, goal.y - y)

    def goal_reached(self) -> bool:
        x, y = self._xy
        goal = self.maze.goal
        return math.hypot(goal.x - x, goal.y - y) <= goal.radius

    def obstacle_to_goal(self) -> bool:
        goal = self.maze.goal
        sight = (*self._xy, goal.x, goal.y)
        reach = self.maze.wall_thickness / 2
        return any(segments_distance(sight, wall) <= reach for wall in self._walls)
