"""The fan: every validation episode's path in its maze, coloured by how it ended.

This is the picture to look at before putting a program on the robot: a tight
green fan is a program that works on any noise, a fan splitting into green and
red is one that works when it is lucky.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from matplotlib.lines import Line2D

from dogbot.maze.model import Maze
from dogbot.viz.draw import draw_maze, legend_below, panel_grid, save_png

OUTCOME_COLOURS = {"goal": "#2e9e44", "dead": "#d62728", "time": "#ff7f0e"}
OUTCOME_LABELS = {"goal": "reached the goal", "dead": "dead (one action repeated)", "time": "out of time"}


Path2D = Sequence[tuple[float, float]]


@dataclass(frozen=True)
class FanPanel:
    """One maze's episodes: each path with how it ended ("goal", "dead" or "time"),
    and the success count with its 95 % interval for the title."""

    maze: Maze
    episodes: Sequence[tuple[Path2D, str]]
    successes: int
    trials: int
    interval: tuple[float, float]


def fan_figure(panels: Sequence[FanPanel], settings: Sequence[str] = ()) -> Figure:
    """One panel per maze: side by side, or a grid for more than four (a maze family's test mazes).
    ``settings`` (``key=value``, as given to ``--set``), the changes to the program's config the
    episodes ran under, end every panel's title: a fan drawn on another gait must not pass for the
    program's own."""
    if not panels or not all(p.episodes for p in panels):
        raise ValueError("the fan needs the episodes' paths")
    figure, axes = panel_grid(len(panels), (6.0, 6.6))
    under = "\nwith " + ", ".join(settings) if settings else ""
    for ax, panel in zip(axes, panels):
        draw_maze(ax, panel.maze, title=False)
        # Failures last, so that they are not hidden under the successes.
        for path, reason in sorted(panel.episodes, key=lambda e: e[1] == "goal", reverse=True):
            xs, ys = zip(*path)
            ax.plot(xs, ys, color=OUTCOME_COLOURS[reason], linewidth=0.8, alpha=0.45, zorder=3)
            ax.plot(xs[-1:], ys[-1:], marker="o", markersize=2.5, color=OUTCOME_COLOURS[reason], zorder=3)
        low, high = panel.interval
        rate = panel.successes / panel.trials
        ax.set_title(f"{panel.maze.name}: {panel.successes}/{panel.trials} reach the goal "
                     f"({rate:.0%}, 95 % CI {low:.0%}–{high:.0%}){under}")
        if len(panels) > 4:
            ax.title.set_fontsize(8)  # a grid: the titles must fit their panels
        reasons = [reason for _, reason in panel.episodes]
        handles = [Line2D([], [], color=OUTCOME_COLOURS[r], label=f"{OUTCOME_LABELS[r]}: {reasons.count(r)}")
                   for r in OUTCOME_COLOURS]
        legend_below(ax, handles)
    return figure


def fan_plot(panels: Sequence[FanPanel], out: str | Path, settings: Sequence[str] = ()) -> Path:
    """The fan (``fan_figure``) written to ``out``."""
    return save_png(fan_figure(panels, settings), out)
