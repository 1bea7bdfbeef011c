"""Pictures of a replayed episode: a still PNG, an animated GIF, or a live window."""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from matplotlib.axes import Axes

from dogbot.atomic import write_bytes
from dogbot.episode.runner import EpisodeResult
from dogbot.maze.model import Maze
from dogbot.viz.draw import READING_PAD, draw_maze, draw_reading, draw_robot, draw_trajectory, legend_below, new_figure
from dogbot.viz.run import episode_poses, path_plot

FRAME_MS = 200
"""One program step per frame, five a second: slow enough to follow the sensors."""


def episode_frames(ax: Axes, maze: Maze, result: EpisodeResult) -> tuple[int, Callable[[int], None]]:
    """The maze drawn once on ``ax``; the number of frames, and what draws frame i over it: the path
    so far, the robot at step i, the six sensors it reads there and the action it chooses from them."""
    draw_maze(ax, maze)
    poses, sensors = episode_poses(result)
    actions = [step.action for step in result.trajectory]
    static = set(ax.get_children())
    title = f"{maze.name}: {result.stop_reason} after {result.time} steps"

    def frame(i: int) -> None:
        for artist in set(ax.get_children()) - static:
            artist.remove()  # the last frame's robot, path and reading; the maze stays drawn
        draw_trajectory(ax, poses[: i + 1], sensors[: i + 1])
        draw_robot(ax, poses[i], sensors[i])
        # The last pose has no action: the episode ended there.
        draw_reading(ax, sensors[i], actions[i] if i < len(actions) else f"end ({result.stop_reason})")
        legend_below(ax)
        ax.set_title(f"{title} (step {i})", pad=READING_PAD)

    return len(poses), frame


def _animation(figure, ax, maze: Maze, result: EpisodeResult):  # type: ignore[no-untyped-def]
    from matplotlib.animation import FuncAnimation

    frames, draw = episode_frames(ax, maze, result)

    def frame(i: int) -> list:  # type: ignore[type-arg]
        draw(i)
        return []

    return FuncAnimation(figure, frame, frames=frames, interval=FRAME_MS, blit=False, repeat=False)


def write_picture(maze: Maze, result: EpisodeResult, out: str | Path) -> Path:
    """``.gif``: an animation of the episode; anything else: the PNG path picture."""
    out = Path(out)
    if out.suffix.lower() != ".gif":
        return path_plot(maze, result, out)
    from matplotlib.animation import PillowWriter

    figure, ax = new_figure()
    animation = _animation(figure, ax, maze, result)
    # PillowWriter wants a file name; render beside nothing, then write atomically.
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp) / "episode.gif"
        animation.save(scratch, writer=PillowWriter(fps=1000 // FRAME_MS))
        write_bytes(out, scratch.read_bytes())
    return out


def display_missing() -> str | None:
    """Why no window can open here, or None when one can."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY and WAYLAND_DISPLAY are not set)"
    import matplotlib

    backend = matplotlib.get_backend().lower()
    if backend in ("agg", "pdf", "ps", "svg", "cairo", "template") or backend.startswith("module://matplotlib_inline"):
        return f"matplotlib has no interactive backend here (backend {backend!r})"
    return None


def show_live(maze: Maze, result: EpisodeResult) -> None:
    """Animate the episode in a window; returns when the window is closed."""
    import matplotlib.pyplot as plt

    figure = plt.figure(figsize=(6.0, 6.0))
    ax = figure.add_subplot(1, 1, 1)
    animation = _animation(figure, ax, maze, result)  # noqa: F841 - must stay referenced while shown
    plt.show()
