"""Load and validate a maze YAML file (format: docs/maze-format.md).

``load_maze`` raises ConfigError with one line per problem, naming the file and
the key path, e.g. ``mazes/bad.yaml: start.x: 300 is outside bounds [0, 240]``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from pathlib import Path

import pydantic

from dogbot.errors import ConfigError
from dogbot.maze.freespace import goal_cells, occupancy, reachable, required_clearance
from dogbot.maze.grid import GridMazeSpec, find, grid_walls, parse_rows
from dogbot.maze.model import Goal, Maze
from dogbot.maze.schema import MAX_SIDE, MazeSpec
from dogbot.maze.shapes import body_wall_distance, point_distance
from dogbot.robot import CLEARANCE, HALF_W, Pose
from dogbot.validation import config_error_from, describe, read_yaml


def fmt(value: float) -> str:
    """A number as a user wrote it: 300 rather than 300.0."""
    return str(int(value)) if float(value).is_integer() else f"{value:.4g}"


def load_maze(path: str | Path) -> Maze:
    """Read, validate and convert a maze file. Headings become radians."""
    data, raw = read_yaml(path)
    if not isinstance(data, dict):
        what = "the file is empty" if data is None else f"expected a mapping of maze keys, got {describe(data)}"
        raise ConfigError(what, source=path)
    if "maze" in data and "walls" not in data and "grid" not in data:
        raise ConfigError("a config, not a maze file (its maze: names the maze)", source=path)
    if "grid" in data:
        maze = _from_grid(data, raw, path)
    else:
        maze = _from_segments(data, raw, path)
    check_maze(maze, source=path)
    return dataclasses.replace(maze, warnings=tuple(maze_warnings(maze)))


def _from_segments(data: dict[str, object], raw: bytes, path: str | Path) -> Maze:
    try:
        spec = MazeSpec.model_validate(data)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path) from None
    return Maze(
        name=spec.name,
        description=spec.description,
        width=spec.bounds[0],
        height=spec.bounds[1],
        walls=tuple(spec.walls),
        start=Pose(spec.start.x, spec.start.y, math.radians(spec.start.heading)),
        goal=Goal(spec.goal.x, spec.goal.y, spec.goal.radius),
        wall_thickness=spec.wall_thickness,
        sha256=hashlib.sha256(raw).hexdigest(),
        source=str(path),
    )


def _from_grid(data: dict[str, object], raw: bytes, path: str | Path) -> Maze:
    """The ASCII-grid form (dogbot.maze.grid): cell centres for S and G, outlines of # as walls."""
    try:
        spec = GridMazeSpec.model_validate(data)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path) from None
    cell = spec.grid.cell
    rows = parse_rows(spec.grid.rows, path)
    for side, cells in (("columns", len(rows[0])), ("rows", len(rows))):
        if cells * cell > MAX_SIDE:  # as a segment maze's bounds: the free-space grid stays small
            raise ConfigError(f"{cells} {side} of {fmt(cell)} cm make a side of {fmt(cells * cell)} cm; at most "
                              f"{fmt(MAX_SIDE)}", source=path, key="grid.rows")
    (sx, sy), (gx, gy) = find(rows, "S"), find(rows, "G")
    return Maze(
        name=spec.name,
        description=spec.description,
        width=len(rows[0]) * cell,
        height=len(rows) * cell,
        walls=grid_walls(rows, cell),
        start=Pose((sx + 0.5) * cell, (sy + 0.5) * cell, math.radians(spec.grid.heading)),
        goal=Goal((gx + 0.5) * cell, (gy + 0.5) * cell, spec.grid.goal_radius or cell / 2),
        wall_thickness=spec.wall_thickness,
        sha256=hashlib.sha256(raw).hexdigest(),
        source=str(path),
    )


def _check_inside(maze: Maze, key: str, x: float, y: float, source: str | Path) -> None:
    for axis, value, limit in (("x", x, maze.width), ("y", y, maze.height)):
        if not 0 <= value <= limit:
            raise ConfigError(f"{fmt(value)} is outside bounds [0, {fmt(limit)}]", source=source, key=f"{key}.{axis}")


def _wall_name(maze: Maze, index: int) -> str:
    """all_walls() lists the four boundary walls first."""
    boundary = len(maze.boundary_walls())
    return "the boundary" if index < boundary else f"walls[{index - boundary}]"


def check_maze(maze: Maze, source: str | Path) -> None:
    """The geometric checks: everything inside the bounds, start and goal clear of walls,
    goal reachable. Raises the first problem as ConfigError."""
    for index, wall in enumerate(maze.walls):
        for k, value in enumerate(wall):
            limit = maze.width if k % 2 == 0 else maze.height
            if not 0 <= value <= limit:
                raise ConfigError(f"{fmt(value)} is outside bounds [0, {fmt(limit)}]", source=source, key=f"walls[{index}][{k}]")
        if wall[:2] == wall[2:]:
            raise ConfigError("wall has zero length", source=source, key=f"walls[{index}]")

    start, goal = maze.start, maze.goal
    _check_inside(maze, "start", start.x, start.y, source)
    _check_inside(maze, "goal", goal.x, goal.y, source)

    to_goal = math.hypot(goal.x - start.x, goal.y - start.y)
    if to_goal <= goal.radius:  # the referee's test: every episode would end at its start, before a step
        raise ConfigError(f"({fmt(start.x)}, {fmt(start.y)}) is inside the goal circle ({fmt(round(to_goal, 1))} cm "
                          f"from its centre, radius {fmt(goal.radius)}): every episode would end before its first step",
                          source=source, key="start")

    walls = maze.all_walls()
    need = required_clearance(maze)
    half = maze.wall_thickness / 2
    for index, wall in enumerate(walls):
        gap = point_distance(start.x, start.y, wall)
        if gap < need:
            raise ConfigError(
                f"({fmt(start.x)}, {fmt(start.y)}) is {fmt(round(gap, 1))} cm from {_wall_name(maze, index)};"
                f" the robot's centre needs {fmt(need)} cm",
                source=source,
                key="start",
            )
    for index, wall in enumerate(walls):
        if body_wall_distance(start, wall) < half:
            raise ConfigError(
                f"the robot's body at heading {fmt(math.degrees(start.heading))}° overlaps {_wall_name(maze, index)}",
                source=source,
                key="start",
            )
    for index, wall in enumerate(walls):
        if point_distance(goal.x, goal.y, wall) <= half:
            raise ConfigError(f"centre ({fmt(goal.x)}, {fmt(goal.y)}) is inside {_wall_name(maze, index)}", source=source, key="goal")
    if not goal_cells(maze, occupancy(maze)).any():
        raise ConfigError(
            f"no point of the goal circle is {fmt(need)} cm from every wall, so the robot's centre cannot enter it;"
            " move the goal or make its radius larger",
            source=source,
            key="goal",
        )
    if not reachable(maze):
        raise ConfigError(
            f"cannot be reached from the start: the robot needs gaps of {fmt(2 * CLEARANCE)} cm between walls",
            source=source,
            key="goal",
        )



def maze_warnings(maze: Maze) -> list[str]:
    """Legal but doubtful layouts, one line each: a goal centre closer to a wall than half
    the robot's width, which the robot's centre cannot reach, so that a robot hugging
    that wall passes beside the goal rather than through its middle."""
    goal, half = maze.goal, maze.wall_thickness / 2
    found = []
    for index, wall in enumerate(maze.all_walls()):
        gap = point_distance(goal.x, goal.y, wall) - half
        if gap < HALF_W:
            found.append(
                f"goal: its centre is {fmt(round(gap, 1))} cm from {_wall_name(maze, index)}, less than half the"
                f" robot's width ({fmt(HALF_W)} cm): wall-hugging paths cannot enter its middle"
            )
    return found
