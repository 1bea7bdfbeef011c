"""Drawing primitives with matplotlib (Agg, no pyplot): the maze, the robot, trajectories.

Figures are built from ``matplotlib.figure.Figure`` directly, so nothing touches
pyplot's global state and drawing works headless and in threads. Every
picture dogbot writes (maze show, run folders, replay, reports) is made of
these, on its own axes, and saved with ``save_png``.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrow, Polygon

from dogbot.atomic import check_target, write_bytes
from dogbot.errors import OutputError
from dogbot.maze.model import Maze, Wall
from dogbot.robot import HULL, SENSOR_SEGMENTS, Pose
from dogbot.vocabulary import SENSORS

WALL_COLOUR = "#333333"
GOAL_COLOUR = "#2e9e44"
START_COLOUR = "#1f5fbf"
TOUCH_COLOUR = "#e02020"
SENSOR_COLOUR = "#7a7a7a"
PATH_LABEL = "path of the robot's centre"
CONTACT_LABEL = "steps with a sensor touching"


def _wall_outline(wall: Wall, thickness: float) -> list[tuple[float, float]]:
    """A wall as the rectangle it occupies, extended by half its thickness at both ends."""
    x1, y1, x2, y2 = wall
    length = math.hypot(x2 - x1, y2 - y1) or 1.0
    ux, uy = (x2 - x1) / length, (y2 - y1) / length  # along the wall
    h = thickness / 2
    ax, ay, bx, by = x1 - ux * h, y1 - uy * h, x2 + ux * h, y2 + uy * h
    nx, ny = -uy * h, ux * h  # across it
    return [(ax + nx, ay + ny), (bx + nx, by + ny), (bx - nx, by - ny), (ax - nx, ay - ny)]


def _to_world(pose: Pose, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(pose.heading), math.sin(pose.heading)
    return (pose.x + c * x - s * y, pose.y + s * x + c * y)


def draw_maze(ax: Axes, maze: Maze, *, title: bool = True) -> None:
    """Walls (with their thickness, boundary included), the start pose as an arrow, the goal circle."""
    outlines = [_wall_outline(w, maze.wall_thickness) for w in maze.all_walls()]
    ax.add_collection(PolyCollection(outlines, facecolors=WALL_COLOUR, edgecolors=WALL_COLOUR, linewidths=0.5, zorder=2))
    goal = maze.goal
    ax.add_patch(Circle((goal.x, goal.y), goal.radius, facecolor=GOAL_COLOUR, alpha=0.3, edgecolor=GOAL_COLOUR, zorder=1))
    ax.plot([goal.x], [goal.y], marker="+", color=GOAL_COLOUR, zorder=3)
    start = maze.start
    length = 25.0
    ax.add_patch(
        FancyArrow(
            start.x, start.y, length * math.cos(start.heading), length * math.sin(start.heading),
            width=2.5, head_width=9, head_length=8, length_includes_head=True, color=START_COLOUR, zorder=4,
        )
    )
    margin = maze.wall_thickness + 2
    ax.set_xlim(-margin, maze.width + margin)
    ax.set_ylim(-margin, maze.height + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    if title:
        ax.set_title(maze.name)


def draw_robot(ax: Axes, pose: Pose, sensors: Sequence[bool] | None = None, *, labels: bool = False, alpha: float = 1.0) -> None:
    """The hull and the six sensor segments at ``pose``; touching sensors in red.

    ``sensors`` is the six booleans in vocabulary.SENSORS order, or None for "no reading".
    """
    if sensors is not None and len(sensors) != len(SENSORS):
        raise ValueError(f"expected {len(SENSORS)} sensor values, got {len(sensors)}")
    hull = [_to_world(pose, x, y) for x, y in HULL]
    ax.add_patch(Polygon(hull, closed=True, facecolor="#f2c14e", edgecolor="#8a6d1f", alpha=alpha, zorder=5))
    nose = _to_world(pose, HULL[0][0] * 0.6, 0.0)
    ax.plot([pose.x, nose[0]], [pose.y, nose[1]], color="#8a6d1f", linewidth=1, alpha=alpha, zorder=6)
    for index, name in enumerate(SENSORS):
        x1, y1, x2, y2, radius = SENSOR_SEGMENTS[name]
        touching = bool(sensors[index]) if sensors is not None else False
        (ax1, ay1), (ax2, ay2) = _to_world(pose, x1, y1), _to_world(pose, x2, y2)
        ax.plot(
            [ax1, ax2], [ay1, ay2], color=TOUCH_COLOUR if touching else SENSOR_COLOUR,
            linewidth=3.5 if touching else 2.0, solid_capstyle="round", alpha=alpha, zorder=7,
        )
        if labels:
            _label_sensor(ax, pose, name, (x1 + x2) / 2, (y1 + y2) / 2)


def _label_sensor(ax: Axes, pose: Pose, name: str, mx: float, my: float) -> None:
    """Put a sensor's name just outside the body, away from the centre."""
    distance = math.hypot(mx, my) or 1.0
    push = 6.0
    tx, ty = _to_world(pose, mx + mx / distance * push, my + my / distance * push)
    ax.text(tx, ty, name, ha="center", va="center", fontsize=9, zorder=8)


READING_PAD = 20.0
"""Points between the axes and a title drawn over a reading row (``draw_reading``)."""


def draw_reading(ax: Axes, sensors: Sequence[bool], action: str) -> None:
    """Just above the axes, one row: the six sensors by name, the touching ones in red, and the
    action chosen from them. Give the title ``pad=READING_PAD`` to keep it clear of the row."""
    if len(sensors) != len(SENSORS):
        raise ValueError(f"expected {len(SENSORS)} sensor values, got {len(sensors)}")
    row = {"transform": ax.transAxes, "va": "bottom", "fontsize": 9}
    ax.text(0.0, 1.01, "sensors", color=SENSOR_COLOUR, **row)
    for index, (name, touching) in enumerate(zip(SENSORS, sensors)):
        ax.text(0.16 + 0.08 * index, 1.01, name, color=TOUCH_COLOUR if touching else SENSOR_COLOUR,
                fontweight="bold" if touching else "normal", **row)
    ax.text(1.0, 1.01, f"action {action}", ha="right", color=START_COLOUR, fontweight="bold", **row)


def draw_trajectory(ax: Axes, poses: Sequence[Pose], contacts: Sequence[bool | Sequence[bool]] | None = None) -> None:
    """The path of the robot's centre; steps with a contact (any sensor True) marked in red.

    ``contacts`` has one entry per pose: a bool, or the six sensor booleans.
    """
    if not poses:
        return
    xs = np.array([p.x for p in poses])
    ys = np.array([p.y for p in poses])
    ax.plot(xs, ys, color=START_COLOUR, linewidth=1.2, zorder=3, label=PATH_LABEL)
    ax.plot(xs[-1:], ys[-1:], marker="o", color=START_COLOUR, markersize=4, zorder=3)
    if contacts is not None:
        if len(contacts) != len(poses):
            raise ValueError(f"got {len(contacts)} contact entries for {len(poses)} poses")
        hit = np.array([c if isinstance(c, bool) else any(c) for c in contacts], dtype=bool)
        # Labelled only when there are marks: a legend entry for nothing drawn would mislead.
        ax.plot(xs[hit], ys[hit], linestyle="none", marker=".", color=TOUCH_COLOUR, markersize=5, zorder=4,
                label=CONTACT_LABEL if hit.any() else None)


def legend_below(ax: Axes, handles: Sequence[Artist] | None = None) -> None:
    """The legend under the axes, where it hides no part of the maze; none when nothing is labelled."""
    if handles is None:
        handles = ax.get_legend_handles_labels()[0]
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=8, frameon=False)


def new_figure(size: tuple[float, float] = (6.0, 6.0)) -> tuple[Figure, Axes]:
    """A figure on its own Agg canvas, with one axes."""
    figure = Figure(figsize=size, dpi=100)
    FigureCanvasAgg(figure)
    return figure, figure.add_subplot(1, 1, 1)


def panel_grid(panels: int, size: tuple[float, float]) -> tuple[Figure, list[Axes]]:
    """A figure of ``panels`` axes of ``size`` inches each: side by side up to four, else
    as near a square grid as the count allows (a set of mazes, a fan over many mazes)."""
    columns = panels if panels <= 4 else math.ceil(math.sqrt(panels))
    rows = math.ceil(panels / columns)
    figure = Figure(figsize=(size[0] * columns, size[1] * rows), dpi=100)
    FigureCanvasAgg(figure)
    return figure, [figure.add_subplot(rows, columns, i + 1) for i in range(panels)]


PICTURE_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf", ".jpg": "jpeg", ".jpeg": "jpeg"}
"""What a still picture's file extension asks matplotlib for."""


def picture_format(out: str | Path, extra: tuple[str, ...] = ()) -> str:
    """The format ``out``'s extension names; an extension we cannot write, or a target that is
    not a regular file, is a one-line error (never PNG bytes under a .bmp name). ``extra``:
    further extensions the caller handles. Commands call it on their outputs before any work."""
    check_target(out)
    suffix = Path(out).suffix.lower()
    if suffix in extra:
        return suffix[1:]
    if suffix not in PICTURE_FORMATS:
        known = ", ".join(list(PICTURE_FORMATS) + list(extra))
        kind = f"a {suffix} picture" if suffix else "a picture without an extension"
        raise OutputError(f"cannot write {kind}; use one of {known}", source=out)
    return PICTURE_FORMATS[suffix]


def save_png(figure: Figure, out: str | Path) -> Path:
    """Render in the format ``out``'s extension names (PNG, SVG, PDF, JPEG) to bytes first,
    then write atomically: a reader never sees half a picture."""
    kind = picture_format(out)
    buffer = io.BytesIO()
    metadata = {"Software": None} if kind == "png" else None  # PNG: no version stamp, reproducible bytes
    figure.savefig(buffer, format=kind, bbox_inches="tight", metadata=metadata)
    out = Path(out)
    write_bytes(out, buffer.getvalue())
    return out
