"""Generated mazes: the same seed gives the same file, and every maze is a valid perfect maze
with room to turn round, fillets in its concave corners, a corner start and a far goal."""

from __future__ import annotations

import math

import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.maze.freespace import reachable
from dogbot.maze.generate import (
    SPIN_RADIUS,
    MazeParameters,
    _distances,
    _walled,
    generate,
    layout,
    max_fillet,
)
from dogbot.maze.loader import load_maze

SIZES = [(3, 3), (4, 4), (5, 3), (2, 6)]


def test_same_seed_same_bytes_other_seed_other_maze():
    first = generate(MazeParameters(17, 4, 4)).yaml()
    assert generate(MazeParameters(17, 4, 4)).yaml() == first
    others = {generate(MazeParameters(seed, 4, 4)).yaml() for seed in range(18, 28)}
    assert first not in others and len(others) == 10


@pytest.mark.parametrize("cols, rows", SIZES)
def test_every_maze_is_a_perfect_maze_with_a_corner_start_and_the_farthest_goal(cols, rows):
    for seed in range(40):
        plan = layout(seed, cols, rows)
        cells = cols * rows
        distance = _distances(plan.passages, cols, rows, plan.start)
        assert len(plan.passages) == cells - 1 and len(distance) == cells  # a spanning tree: connected, no loop
        assert plan.start[0] in (0, cols - 1) and plan.start[1] in (0, rows - 1)
        dx, dy = round(math.cos(math.radians(plan.heading))), round(math.sin(math.radians(plan.heading)))
        assert plan.is_open(plan.start, (plan.start[0] + dx, plan.start[1] + dy))  # it faces an open side
        assert distance[plan.goal] == max(distance.values()) == plan.path_cells


@pytest.mark.parametrize("cols, rows", SIZES)
def test_every_file_passes_the_loader_and_is_the_generated_maze(tmp_path, cols, rows):
    for seed in range(6):
        made = generate(MazeParameters(seed, cols, rows))
        path = tmp_path / f"{seed}.yaml"
        path.write_text(made.yaml())
        loaded = load_maze(path)  # every check of the loader
        assert loaded == made.maze() and loaded.sha256 == made.maze().sha256
        # Wide enough to spin in place everywhere on the way (hull half diagonal plus half a wall).
        assert reachable(loaded, clearance=SPIN_RADIUS + loaded.wall_thickness / 2)


@pytest.mark.parametrize("cell", [47.5, 50.0, 70.0, 100.0])
def test_the_longest_fillet_allowed_still_passes_the_loader(tmp_path, cell):
    """The limit is the fillet's face clearing the robot spinning at a cell centre; the start
    cell always has one in the outer corner, so a limit measured to the centre line wrote
    files the loader refused."""
    parameters = MazeParameters(3, 3, 3, cell=cell, fillet=max_fillet(cell), goal_radius=10)
    assert not list(parameters.problems())
    path = tmp_path / "m.yaml"
    path.write_text(generate(parameters).yaml())
    load_maze(path)  # every check of the loader


def test_a_fillet_in_every_concave_corner_and_nowhere_else():
    made = generate(MazeParameters(3, 4, 3))
    plan, cell = made.plan, made.parameters.cell
    expected = 0
    for vx in range(plan.cols + 1):
        for vy in range(plan.rows + 1):
            for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
                here = (vx if sx > 0 else vx - 1, vy if sy > 0 else vy - 1)
                if 0 <= here[0] < plan.cols and 0 <= here[1] < plan.rows:
                    expected += _walled(plan, here, (here[0] - sx, here[1])) and _walled(plan, here, (here[0], here[1] - sy))
    diagonals = [w for w in made.walls if w[0] != w[2] and w[1] != w[3]]
    assert len(diagonals) == expected > 4  # the four outer corners, and inner ones
    for x1, y1, x2, y2 in diagonals:
        assert abs(x2 - x1) == abs(y2 - y1) == made.parameters.fillet
        # Each lies on the wall faces of one corner, one wall's half thickness from the grid lines.
        assert {round(v % cell, 6) for v in (x1, x2)} & {1.0, cell - 1.0}
    straight = [w for w in made.walls if w not in diagonals]
    assert all(v % cell == 0 for w in straight for v in w)


@pytest.mark.parametrize(
    "parameters, option",
    [(MazeParameters(0, 4, 4, cell=30), "cell"), (MazeParameters(0, 4, 4, fillet=60), "fillet"),
     (MazeParameters(0, 0, 4), "cols"), (MazeParameters(0, 1, 1), "cols"), (MazeParameters(0, 4, 4, goal_radius=40), "goal_radius"),
     (MazeParameters(0, 20, 3, cell=150), "cell"), (MazeParameters(0, 2, 2, cell=float("inf")), "cell")],
)
def test_impossible_parameters_are_named(parameters, option):
    assert [name for name, _ in parameters.problems()][:1] == [option]


def test_generate_and_show_commands(tmp_path):
    runner = CliRunner()
    one = runner.invoke(main, ["maze", "generate", "--seed", "5", "--cols", "3", "--rows", "4", "--out", str(tmp_path / "m.yaml")])
    assert one.exit_code == 0, one.output
    assert (tmp_path / "m.yaml").read_text() == generate(MazeParameters(5, 3, 4)).yaml()
    printed = runner.invoke(main, ["maze", "generate", "--seed", "5", "--cols", "3", "--rows", "4"])
    assert printed.output == (tmp_path / "m.yaml").read_text()
    many = runner.invoke(main, ["maze", "generate", "--seed", "8", "--cols", "3", "--rows", "3", "--count", "5",
                                "--out", str(tmp_path / "set")])
    assert many.exit_code == 0, many.output
    assert {p.name for p in (tmp_path / "set").iterdir()} == {f"gen-3x3-s{s}.yaml" for s in range(8, 13)}
    shown = runner.invoke(main, ["maze", "show", str(tmp_path / "set"), "--out", str(tmp_path / "set.png")])
    assert shown.exit_code == 0, shown.output
    assert (tmp_path / "set.png").read_bytes()[:4] == b"\x89PNG"
    bad = runner.invoke(main, ["maze", "generate", "--seed", "1", "--cols", "3", "--rows", "3", "--cell", "20"])
    assert bad.exit_code == 2 and bad.output.startswith("Error: --cell: must be at least 46.8 cm")
    assert len(bad.output.strip().splitlines()) == 1
    unfolded = runner.invoke(main, ["maze", "generate", "--seed", "1", "--cols", "3", "--rows", "3", "--count", "2"])
    assert unfolded.exit_code == 2 and "--count needs --out DIR" in unfolded.output
