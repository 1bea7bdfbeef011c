"""The report's pictures (Agg, no pyplot): success probability and best fitness by generation."""

from __future__ import annotations

import re
import statistics
from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes

from dogbot.viz.draw import new_figure, save_png
from dogbot.viz.series import fill_by_generation, generation_axis, plot_by_generation


def slug(label: str) -> str:
    """A file-name-safe form of a group label."""
    return re.sub(r"[^A-Za-z0-9._+-]+", "_", label).strip("_") or "config"


def draw_success(ax: Axes, curves: dict[str, Sequence[float]]) -> None:
    """One step curve per labelled group: the share of its runs solved by each generation.
    A group without a curve (no finished run) is left out of the legend too."""
    for label, curve in curves.items():
        if curve:
            plot_by_generation(ax, range(len(curve)), curve, step=True, label=label)
    generation_axis(ax)
    ax.set_ylabel("P(solved by generation)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize="small")


def success_figure(curves: dict[str, Sequence[float]], out: Path) -> Path:
    figure, ax = new_figure((7.0, 4.5))
    draw_success(ax, curves)
    ax.set_title("Cumulative success probability")
    return save_png(figure, out)


def draw_quartiles(ax: Axes, by_generation: Sequence[Sequence[float]]) -> None:
    """Quartiles of the runs' best fitness, one column of values per generation."""
    columns = [c for c in by_generation if c]
    generations = range(len(columns))
    if columns:
        quartiles = [statistics.quantiles(c, n=4, method="inclusive") if len(c) > 1 else [c[0]] * 3 for c in columns]
        fill_by_generation(ax, generations, [q[0] for q in quartiles], [q[2] for q in quartiles], alpha=0.3,
                           label="quartiles")
        plot_by_generation(ax, generations, [q[1] for q in quartiles], label="median")
        ax.legend(loc="best", fontsize="small")
    generation_axis(ax)
    ax.set_ylabel("best fitness of the generation")
    ax.grid(alpha=0.3)


def fitness_figure(title: str, by_generation: Sequence[Sequence[float]], out: Path) -> Path:
    figure, ax = new_figure((7.0, 4.5))
    draw_quartiles(ax, by_generation)
    ax.set_title(title)
    return save_png(figure, out)
