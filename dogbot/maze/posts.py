"""Posts: short free-standing walls across the corridors of a generated maze.

Why: in a perfect maze of bare corridors the five-node feeler follower (left on
the right feeler, right on the left one, else forward) is the generalist, and
one random program in a few thousand is one (README, "How rare the generalist
is"). A post stands across a corridor off one of its walls, where the robot
hugging that wall meets it with the front bar alone, between the two feelers,
and the feeler follower walks on into it. A program must also read the bar.

A through cell is one open at both ends along one axis and walled on at least
one side of the other (a corridor, or the bar of a T), neither the start nor the
goal. Each gets a post with probability ``share``: a wall of ``length`` cm
across the corridor at the cell's middle, ``offset`` cm off the face of a side
wall (of one of the two, drawn, where both stand). The far side leaves
room for the robot to spin in place (``max_post_reach``). All draws come from
``numpy.random.default_rng([POST_STREAM, seed])``, apart from the layout's own
generator, so the posts add to a layout and change nothing of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from dogbot.maze.model import Wall

if TYPE_CHECKING:
    from dogbot.maze.generate import Cell, Layout

POST_STREAM = 0x9057  # "post": keeps these draws apart from the layout's generator of the same seed


def max_post_reach(cell: float, wall_thickness: float, spin_radius: float) -> float:
    """The most a post may reach from its wall's face (offset + length, cm): the corridor's other
    side must hold the circle the robot sweeps spinning in place."""
    return cell - wall_thickness - 2 * spin_radius


def through_cells(plan: "Layout") -> list[tuple["Cell", bool, tuple[bool, ...]]]:
    """(cell, runs east-west, which of its low and high sides are walled) for every through cell,
    column by column: open at both ends along one axis and walled on at least one side of the
    other; never the start or the goal."""
    out = []
    for x in range(plan.cols):
        for y in range(plan.rows):
            here = (x, y)
            if here in (plan.start, plan.goal):
                continue
            west_east = [plan.is_open(here, n) for n in ((x - 1, y), (x + 1, y))]
            south_north = [plan.is_open(here, n) for n in ((x, y - 1), (x, y + 1))]
            for east_west, ends, sides in ((True, west_east, south_north), (False, south_north, west_east)):
                if all(ends) and not all(sides):
                    out.append((here, east_west, tuple(not side for side in sides)))
    return out


def post_walls(plan: "Layout", seed: int, cell: float, share: float, offset: float, length: float,
               wall_thickness: float) -> list[Wall]:
    """The posts of maze ``seed`` (none when ``share`` is 0: no draw is made)."""
    if share <= 0:
        return []
    rng = np.random.default_rng([POST_STREAM, seed])
    half = wall_thickness / 2
    walls: list[Wall] = []
    for (x, y), east_west, walled in through_cells(plan):
        placed, side = rng.random() < share, int(rng.integers(2))  # both drawn for every cell
        if not placed:
            continue
        if not walled[side]:  # a T: the post stands off the one side wall there is
            side = 1 - side
        # The side wall's face the post stands off (0: the low one), and the direction into the corridor.
        grid_line = (y if east_west else x) + side
        inward = 1 if side == 0 else -1
        near = grid_line * cell + inward * (half + offset)
        far = near + inward * length
        middle = ((x if east_west else y) + 0.5) * cell
        walls.append((middle, near, middle, far) if east_west else (near, middle, far, middle))
    return walls
