"""Pictures of a maze file (``dogbot maze show``) and of the robot's sensor layout (the README's)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from dogbot.maze.loader import load_maze
from dogbot.resources import resolve_maze
from dogbot.robot import Pose
from dogbot.viz.draw import START_COLOUR, draw_maze, draw_robot, new_figure, picture_format, save_png


def show_maze(maze_file: str | Path, out: str | Path | None = None, warn: Callable[[str], object] = print) -> Path:
    """Draw a maze file, or a shipped maze named (``maze1``), to a picture (default:
    ``<maze name>.png`` in the current folder, never beside the maze, which may be the
    installed or checked-out one); return the path written. ``warn`` gets the maze's warnings."""
    path = resolve_maze(maze_file)
    out = Path(f"{path.stem}.png") if out is None else Path(out)
    picture_format(out)  # refused before the maze is read
    maze = load_maze(path)
    for warning in maze.warnings:
        warn(f"Warning: {maze_file}: {warning}")
    figure, ax = new_figure()
    draw_maze(ax, maze)
    draw_robot(ax, maze.start, alpha=0.35)
    return save_png(figure, out)


def sensor_layout_figure(out: str | Path) -> Path:
    """The robot seen from above, nose to the right, its six sensors labelled (for the README)."""
    figure, ax = new_figure((5.0, 4.0))
    draw_robot(ax, Pose(0.0, 0.0, 0.0), labels=True)
    # The heading arrow goes in a free corner: in front of the nose it would hide TS1's label.
    ax.annotate("", xy=(42, -19), xytext=(28, -19), arrowprops={"arrowstyle": "->", "color": START_COLOUR})
    ax.text(35, -16, "forward (+x)", ha="center", fontsize=8, color=START_COLOUR)
    ax.set_xlim(-28, 45)
    ax.set_ylim(-24, 24)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm, robot frame)")
    ax.set_ylabel("y (cm)")
    ax.set_title("Touch sensors: feelers SL, SR; bumpers TS1-TS4", fontsize=10)
    ax.grid(True, linewidth=0.3)
    return save_png(figure, out)
