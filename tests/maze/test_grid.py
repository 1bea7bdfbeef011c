"""The ASCII-grid form of a maze file."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from dogbot.errors import ConfigError
from dogbot.maze.freespace import reachable
from dogbot.maze.loader import load_maze

TINY = """\
name: tiny
grid:
  cell: 80
  heading: 90
  rows: |
{rows}
"""


def write(tmp_path: Path, rows: str, extra: str = "") -> Path:
    path = tmp_path / "g.yaml"
    indented = "\n".join("    " + line for line in rows.splitlines())
    path.write_text(TINY.format(rows=indented) + extra)
    return path


def test_grid_becomes_walls_start_and_goal(tmp_path: Path) -> None:
    maze = load_maze(write(tmp_path, "...G\n.##.\nS..."))
    assert (maze.width, maze.height) == (320, 240)
    # The block of two '#' cells in the middle row, outlined; the top row is y = 160..240.
    assert sorted(maze.walls) == sorted(
        [(80, 80, 240, 80), (80, 160, 240, 160), (80, 80, 80, 160), (240, 80, 240, 160)]
    )
    assert (maze.start.x, maze.start.y, maze.start.heading) == (40, 40, pytest.approx(math.pi / 2))
    assert (maze.goal.x, maze.goal.y, maze.goal.radius) == (280, 200, 40)
    assert reachable(maze)


def test_cells_on_the_bounds_leave_the_edge_to_the_boundary(tmp_path: Path) -> None:
    maze = load_maze(write(tmp_path, "#..G\n#...\nS..."))
    # Only the inner side of the '#' column (x = 80, y from 80 to 240) and its bottom.
    assert sorted(maze.walls) == sorted([(0, 80, 80, 80), (80, 80, 80, 240)])


@pytest.mark.parametrize(
    ("rows", "extra", "expected"),
    [
        ("...G\n.##\nS...", "", "grid.rows: line 2 has 3 cells, line 1 has 4"),
        ("...G\n.#x.\nS...", "", "grid.rows: line 2, column 3: unknown cell 'x' (use # . S G)"),
        ("...G\n.##.\n....", "", "grid.rows: expected one S, found 0"),
        ("...G\n.##.\nS...", "walls: []\n", "walls: unknown key"),
        ("...G\n####\nS...", "", "goal: cannot be reached from the start: the robot needs gaps of 28 cm between walls"),
    ],
)
def test_grid_errors(tmp_path: Path, rows: str, extra: str, expected: str) -> None:
    path = write(tmp_path, rows, extra)
    with pytest.raises(ConfigError) as caught:
        load_maze(path)
    assert str(caught.value) == f"{path}: {expected}"
