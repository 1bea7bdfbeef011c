"""Series by generation: the lines, steps and bands of the fitness and success pictures.

matplotlib draws a one-point line, step or band as nothing at all: a line of
zero length, a band of zero width, on axes that span -0.04 to 0.04. A run
solved in generation 0 has exactly one point, so every series by generation
goes through here: a single generation is spread over its own width (from
g - 0.5 to g + 0.5) and marked at g, so it shows as a point on a short level
line, and its legend entry shows the same mark.
"""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

HALF_WIDTH = 0.5
"""How far a lone generation's level line reaches either side of it."""


def _spread(generations: Sequence[int], *columns: Sequence[float]) -> tuple[list[float], list[list[float]]]:
    """The generations and their values, a single generation widened to three points at one level."""
    if len(generations) != 1:
        return [float(g) for g in generations], [list(c) for c in columns]
    g = float(generations[0])
    return [g - HALF_WIDTH, g, g + HALF_WIDTH], [[c[0]] * 3 for c in columns]


def plot_by_generation(ax: Axes, generations: Sequence[int], values: Sequence[float], *, step: bool = False,
                       **style: object) -> Line2D:
    """One value per generation as a line (``step``: held until the next generation)."""
    if len(generations) != len(values):
        raise ValueError(f"got {len(values)} values for {len(generations)} generations")
    xs, (ys,) = _spread(generations, values)
    if len(generations) == 1:
        style = {"marker": "o", "markevery": [1], **style}  # the mark sits on the generation itself
    if step:
        style["drawstyle"] = "steps-post"
    (line,) = ax.plot(xs, ys, **style)
    return line


def fill_by_generation(ax: Axes, generations: Sequence[int], low: Sequence[float], high: Sequence[float],
                       **style: object) -> PolyCollection:
    """A band from ``low`` to ``high``, one pair per generation."""
    if not len(generations) == len(low) == len(high):
        raise ValueError(f"got {len(low)} and {len(high)} bounds for {len(generations)} generations")
    xs, (lows, highs) = _spread(generations, low, high)
    return ax.fill_between(xs, lows, highs, **style)


def generation_axis(ax: Axes) -> None:
    """Label the x axis and tick it at whole generations only (a short run would tick at 0.2, 0.4, ...).
    ``min_n_ticks=1``: by default the locator gives up on whole numbers when fewer than two are in view,
    as with a single generation."""
    ax.set_xlabel("generation")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))
