"""Plane geometry the loader and free-space code share: distances to wall segments."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dogbot.maze.model import Wall
from dogbot.robot import HALF_L, HALF_W, HULL, Pose

FloatArray = NDArray[np.float64]


def segment_distance(px: FloatArray, py: FloatArray, wall: Wall) -> FloatArray:
    """Distance from every point (px, py) to the segment ``wall`` (vectorised)."""
    x1, y1, x2, y2 = wall
    dx, dy = x2 - x1, y2 - y1
    length2 = dx * dx + dy * dy
    if length2 == 0.0:
        return np.hypot(px - x1, py - y1)
    t = np.clip(((px - x1) * dx + (py - y1) * dy) / length2, 0.0, 1.0)
    return np.hypot(px - (x1 + t * dx), py - (y1 + t * dy))


def wall_distance(px: FloatArray, py: FloatArray, walls: tuple[Wall, ...]) -> FloatArray:
    """Distance from every point to the nearest of ``walls`` (their centre lines)."""
    nearest = np.full(np.broadcast(px, py).shape, np.inf)
    for wall in walls:
        np.minimum(nearest, segment_distance(px, py, wall), out=nearest)
    return nearest


def point_distance(x: float, y: float, wall: Wall) -> float:
    """Scalar form of segment_distance."""
    return float(segment_distance(np.array(x), np.array(y), wall))


def _segments_cross(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float], d: tuple[float, float]) -> bool:
    def side(p: tuple[float, float], q: tuple[float, float], r: tuple[float, float]) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    return side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0


def segments_distance(a: Wall, b: Wall) -> float:
    """Distance between two segments: zero where they cross, else from the nearest endpoint."""
    if _segments_cross(a[:2], a[2:], b[:2], b[2:]):
        return 0.0
    return min(point_distance(a[0], a[1], b), point_distance(a[2], a[3], b),
               point_distance(b[0], b[1], a), point_distance(b[2], b[3], a))


def body_wall_distance(pose: Pose, wall: Wall) -> float:
    """Distance between the robot's rectangular hull at ``pose`` and a wall's centre line.

    Zero when the segment crosses or lies inside the hull. Computed in the robot
    frame, where the hull is the axis-aligned box [-HALF_L, HALF_L] x [-HALF_W, HALF_W].
    """
    cos_h, sin_h = math.cos(pose.heading), math.sin(pose.heading)

    def to_robot(x: float, y: float) -> tuple[float, float]:
        dx, dy = x - pose.x, y - pose.y
        return (dx * cos_h + dy * sin_h, -dx * sin_h + dy * cos_h)

    a, b = to_robot(wall[0], wall[1]), to_robot(wall[2], wall[3])

    def inside(p: tuple[float, float]) -> bool:
        return abs(p[0]) <= HALF_L and abs(p[1]) <= HALF_W

    corners = list(HULL)
    edges = list(zip(corners, corners[1:] + corners[:1]))
    if inside(a) or inside(b) or any(_segments_cross(a, b, c, d) for c, d in edges):
        return 0.0

    def box_distance(p: tuple[float, float]) -> float:
        return math.hypot(max(abs(p[0]) - HALF_L, 0.0), max(abs(p[1]) - HALF_W, 0.0))

    robot_wall = (a[0], a[1], b[0], b[1])
    return min(box_distance(a), box_distance(b), *(point_distance(cx, cy, robot_wall) for cx, cy in corners))
