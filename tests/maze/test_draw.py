"""Drawing and ``dogbot maze show``."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from matplotlib.colors import to_hex

from dogbot.cli import main
from dogbot.robot import Pose
from dogbot.viz.draw import TOUCH_COLOUR, draw_robot, draw_trajectory, new_figure
from dogbot.viz.maze import sensor_layout_figure
from tests.maze.conftest import MakeMaze

MAZE1 = Path(__file__).resolve().parents[2] / "mazes" / "maze1.yaml"
PNG = b"\x89PNG\r\n\x1a\n"


def test_maze_show_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "m.png"
    result = CliRunner().invoke(main, ["maze", "show", str(MAZE1), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes().startswith(PNG)
    assert result.output.strip() == f"wrote {out}"
    assert [p.name for p in tmp_path.iterdir()] == ["m.png"]  # no temporary left behind


def test_maze_show_default_output_is_in_the_current_folder_not_beside_the_maze(tmp_path: Path, monkeypatch) -> None:
    (tmp_path / "mazes").mkdir()
    maze = tmp_path / "mazes" / "maze1.yaml"
    shutil.copy(MAZE1, maze)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, ["maze", "show", str(maze)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "maze1.png").read_bytes().startswith(PNG)
    assert not (tmp_path / "mazes" / "maze1.png").exists()


@pytest.mark.parametrize("suffix, magic", [(".svg", b"<?xml"), (".pdf", b"%PDF"), (".jpg", b"\xff\xd8\xff")])
def test_maze_show_writes_the_format_its_extension_names(tmp_path: Path, suffix: str, magic: bytes) -> None:
    out = tmp_path / f"m{suffix}"
    result = CliRunner().invoke(main, ["maze", "show", str(MAZE1), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes().startswith(magic)


def test_maze_show_refuses_an_extension_it_cannot_write(tmp_path: Path) -> None:
    out = tmp_path / "m.bmp"
    result = CliRunner().invoke(main, ["maze", "show", str(MAZE1), "-o", str(out)])
    assert result.exit_code == 1
    assert result.output == f"Error: {out}: cannot write a .bmp picture; use one of .png, .svg, .pdf, .jpg, .jpeg\n"
    assert not out.exists()


def test_maze_show_bad_maze_is_one_line_and_exit_1(make_maze: MakeMaze) -> None:
    path = make_maze(start={"x": 300, "y": 30, "heading": 90})
    result = CliRunner().invoke(main, ["maze", "show", str(path)])
    assert result.exit_code == 1
    assert result.output == f"Error: {path}: start.x: 300 is outside bounds [0, 240]\n"
    assert not path.with_suffix(".png").exists()


def test_maze_show_takes_a_shipped_mazes_name(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, ["maze", "show", "maze1"])
    assert result.exit_code == 0, result.output
    assert result.output == "wrote maze1.png\n" and (tmp_path / "maze1.png").read_bytes().startswith(PNG)
    result = CliRunner().invoke(main, ["maze", "show", "maze9"])
    assert result.exit_code == 1
    assert result.output == "Error: maze9: no such maze file, and no shipped maze of that name (shipped: maze1, maze2, maze2-uturn, maze3)\n"


def test_maze_show_refuses_the_picture_before_reading_the_maze(make_maze: MakeMaze, tmp_path: Path) -> None:
    path = make_maze(start={"x": 300, "y": 30, "heading": 90})  # a bad maze: the picture's error comes first
    result = CliRunner().invoke(main, ["maze", "show", str(path), "-o", str(tmp_path / "m.gif")])
    assert result.exit_code == 1
    assert result.output == f"Error: {tmp_path / 'm.gif'}: cannot write a .gif picture; use one of .png, .svg, .pdf, .jpg, .jpeg\n"


def test_maze_show_names_a_misspelt_key_and_its_close_match(make_maze: MakeMaze) -> None:
    path = make_maze(goal={"x": 200, "y": 200, "raduis": 25})
    result = CliRunner().invoke(main, ["maze", "show", str(path)])
    assert result.exit_code == 1
    assert result.output == f"Error: {path}: goal.raduis: unknown key; did you mean radius?\n"


def test_touching_sensors_are_highlighted() -> None:
    _, ax = new_figure()
    draw_robot(ax, Pose(50, 50, 1.0), (True, False, False, True, False, False))
    red = [line for line in ax.lines if to_hex(line.get_color()) == TOUCH_COLOUR]
    assert len(red) == 2
    _, ax = new_figure()
    draw_robot(ax, Pose(50, 50, 1.0), None)
    assert not [line for line in ax.lines if to_hex(line.get_color()) == TOUCH_COLOUR]


def test_labels_name_all_six_sensors() -> None:
    _, ax = new_figure()
    draw_robot(ax, Pose(0, 0, 0), labels=True)
    assert sorted(t.get_text() for t in ax.texts) == sorted(["SL", "SR", "TS1", "TS2", "TS3", "TS4"])


def test_draw_robot_rejects_a_short_reading() -> None:
    _, ax = new_figure()
    with pytest.raises(ValueError, match="expected 6 sensor values, got 5"):
        draw_robot(ax, Pose(0, 0, 0), (True,) * 5)  # type: ignore[arg-type]


def test_trajectory_marks_contact_steps() -> None:
    _, ax = new_figure()
    poses = [Pose(float(i), 0.0, 0.0) for i in range(5)]
    draw_trajectory(ax, poses, [False, True, (False,) * 6, (False, True, False, False, False, False), False])
    marks = ax.lines[-1]
    assert list(marks.get_xdata()) == [1.0, 3.0]


def test_sensor_layout_figure(tmp_path: Path) -> None:
    out = sensor_layout_figure(tmp_path / "s.png")
    assert out.read_bytes().startswith(PNG)


def test_drawing_never_loads_pyplot(tmp_path: Path) -> None:
    """pyplot's global figure registry would leak across threads and tests; Figure is used directly."""
    code = (
        "import sys; from dogbot.viz.maze import show_maze; "
        f"show_maze({str(MAZE1)!r}, {str(tmp_path / 'x.png')!r}); "
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
