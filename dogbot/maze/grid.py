"""The ASCII-grid form of a maze: a picture of cells instead of wall segments.

```yaml
name: tiny
grid:
  cell: 80            # cm per cell
  heading: 90         # start heading, degrees (default 0)
  rows: |             # top row first; '#' wall, '.' free, 'S' start, 'G' goal
    ...G
    .##.
    S...
```

Each block of ``#`` cells becomes the wall segments around its outline (edges on the
outer bounds are left to the implicit boundary), merged into straight runs.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated

from pydantic import Field, Strict

from dogbot.errors import ConfigError
from dogbot.maze.model import Wall
from dogbot.maze.schema import Length, Number, Side
from dogbot.validation import Schema

CELLS = "#.SG"


class GridSpec(Schema):
    cell: Annotated[Length, Field(le=500)]
    heading: Annotated[Number, Field(ge=-360, le=360)] = 0.0
    goal_radius: Side | None = None
    """Default: half a cell."""
    rows: Annotated[str, Strict()]


class GridMazeSpec(Schema):
    name: Annotated[str, Strict(), Field(min_length=1)]
    description: Annotated[str, Strict()] = ""
    wall_thickness: Annotated[Length, Field(le=50)] = 2.0
    grid: GridSpec


def parse_rows(text: str, source: object) -> list[str]:
    """The grid's rows, bottom row first (so row index = y), checked for shape and symbols."""
    rows = [line.strip() for line in text.strip("\n").splitlines()]
    for number, row in enumerate(rows, start=1):
        if len(row) != len(rows[0]):
            raise ConfigError(f"line {number} has {len(row)} cells, line 1 has {len(rows[0])}", source=str(source), key="grid.rows")
        for column, char in enumerate(row, start=1):
            if char not in CELLS:
                raise ConfigError(f"line {number}, column {column}: unknown cell {char!r} (use # . S G)", source=str(source), key="grid.rows")
    for mark in "SG":
        count = sum(row.count(mark) for row in rows)
        if count != 1:
            raise ConfigError(f"expected one {mark}, found {count}", source=str(source), key="grid.rows")
    return rows[::-1]


def find(rows: list[str], mark: str) -> tuple[int, int]:
    """(column, row) of the one ``mark``."""
    return next((row.index(mark), y) for y, row in enumerate(rows) if mark in row)


def grid_walls(rows: list[str], cell: float) -> tuple[Wall, ...]:
    """The outline of the '#' cells as merged segments, in cm."""
    height, width = len(rows), len(rows[0])

    def wall(x: int, y: int) -> bool:
        return 0 <= x < width and 0 <= y < height and rows[y][x] == "#"

    segments: list[Wall] = []
    # Horizontal edges on grid line y (between rows y-1 and y), skipping the outer bounds.
    for y in range(1, height):
        segments += _runs([wall(x, y - 1) != wall(x, y) for x in range(width)], lambda a, b, y=y: (a * cell, y * cell, b * cell, y * cell))
    for x in range(1, width):
        segments += _runs([wall(x - 1, y) != wall(x, y) for y in range(height)], lambda a, b, x=x: (x * cell, a * cell, x * cell, b * cell))
    return tuple(segments)


def _runs(edges: list[bool], make: Callable[[int, int], Wall]) -> list[Wall]:
    """Merge consecutive True edges into one segment each; ``make(a, b)`` builds it."""
    out: list[Wall] = []
    start = None
    for i, edge in enumerate([*edges, False]):
        if edge and start is None:
            start = i
        elif not edge and start is not None:
            out.append(make(start, i))
            start = None
    return out
