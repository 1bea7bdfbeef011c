"""Pictures of a run: fitness by generation, and an episode's path through the maze."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes

from dogbot.episode.runner import EpisodeResult
from dogbot.maze.model import Maze
from dogbot.robot import Pose
from dogbot.viz.draw import draw_maze, draw_robot, draw_trajectory, legend_below, new_figure, save_png
from dogbot.viz.series import generation_axis, plot_by_generation

FITNESS_LINES = {"best": {"color": "#1f5fbf"}, "mean": {"color": "#999999"},
                 "median": {"color": "#999999", "linestyle": ":"}}
"""The log's columns drawn by generation, and how."""


def draw_fitness(ax: Axes, log: Sequence[dict[str, Any]]) -> None:
    """Best, mean and median fitness of each generation in the log."""
    generations = [row["generation"] for row in log]
    for column, style in FITNESS_LINES.items():
        plot_by_generation(ax, generations, [row[column] for row in log], label=column, **style)
    generation_axis(ax)
    ax.set_ylabel("fitness")
    ax.grid(alpha=0.3)
    if log:
        ax.legend(loc="lower right")


def fitness_plot(log: Sequence[dict[str, Any]], out: Path, title: str = "") -> Path:
    figure, ax = new_figure((7.0, 4.0))
    draw_fitness(ax, log)
    ax.set_title(title)
    return save_png(figure, out)


def episode_poses(result: EpisodeResult) -> tuple[list[Pose], list[tuple[bool, ...]]]:
    """The poses of an episode, start included, and the sensors read at each."""
    poses = [Pose(result.start.x, result.start.y, result.start.heading)]
    sensors = [tuple(result.start.sensors)]
    for step in result.trajectory:
        poses.append(Pose(step.after.x, step.after.y, step.after.heading))
        sensors.append(tuple(step.after.sensors))
    return poses, sensors


def draw_path(ax: Axes, maze: Maze, result: EpisodeResult) -> None:
    """The maze, the episode's path with its contacts, the robot where it ended, and what the marks mean."""
    draw_maze(ax, maze)
    poses, sensors = episode_poses(result)
    draw_trajectory(ax, poses, sensors)
    draw_robot(ax, poses[-1], sensors[-1])
    legend_below(ax)


def path_plot(maze: Maze, result: EpisodeResult, out: Path, title: str = "") -> Path:
    figure, ax = new_figure()
    draw_path(ax, maze, result)
    ax.set_title(title or f"{maze.name}: {result.stop_reason} after {result.time} steps")
    return save_png(figure, out)
