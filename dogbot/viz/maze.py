"""Pictures of maze files (``dogbot maze show``) and of the robot's sensor layout (the README's)."""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from pathlib import Path

from dogbot.errors import ConfigError
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Maze
from dogbot.resources import resolve_maze
from dogbot.robot import Pose
from dogbot.viz.draw import START_COLOUR, draw_maze, draw_robot, new_figure, panel_grid, picture_format, save_png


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


def show_maze_set(mazes: Sequence[Maze], out: str | Path) -> Path:
    """A set of mazes as a grid of small pictures, each titled with its name."""
    figure, axes = panel_grid(len(mazes), (2.6, 2.6))
    for ax, maze in zip(axes, mazes):
        draw_maze(ax, maze, title=False)
        ax.set_title(maze.name, fontsize=8)
        ax.set_xlabel("")
        ax.set_ylabel("")
        ax.tick_params(labelsize=6)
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


def _natural(path: Path) -> list[object]:
    """Sort key: gen-4x4-s2 before gen-4x4-s10."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name)]


def maze_set_files(paths: Sequence[str | Path]) -> list[Path]:
    """The maze files ``paths`` name: each file as given (or a shipped maze's name), each folder's *.yaml files by name."""
    files: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            inside = sorted(path.glob("*.yaml"), key=_natural)
            if not inside:
                raise ConfigError("a folder without maze files (*.yaml)", source=path)
            files += inside
        else:
            files.append(resolve_maze(path))  # a file, or a shipped maze's name
    return files


def show_mazes(paths: Sequence[str | Path], out: str | Path | None = None) -> tuple[Path, list[str]]:
    """``dogbot maze show``: one maze file as ``show_maze`` draws it, or a set (several files,
    or folders of them) as a grid; returns the picture and the mazes' warnings, one line each."""
    files = maze_set_files(paths)
    if out is not None:
        picture_format(out)  # refused before any maze is loaded
    mazes = [load_maze(path) for path in files]
    warnings = [f"{path}: {warning}" for path, maze in zip(files, mazes) for warning in maze.warnings]
    if len(files) == 1 and not Path(paths[0]).is_dir():
        return show_maze(files[0], out, warn=lambda _: None), warnings  # the warnings are returned
    return show_maze_set(mazes, "mazes.png" if out is None else out), warnings
