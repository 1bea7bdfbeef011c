"""The maze loader: conversion to the model and every validation error, pinned by message."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

import pytest

from dogbot.errors import ConfigError
from dogbot.maze.loader import load_maze
from tests.maze.conftest import MakeMaze


def error_of(path: Path | str) -> str:
    with pytest.raises(ConfigError) as caught:
        load_maze(path)
    text = str(caught.value)
    assert "\n" not in text
    return text


def test_converts_degrees_to_radians_and_records_the_file(make_maze: MakeMaze) -> None:
    path = make_maze(start={"x": 40, "y": 30, "heading": 135})
    maze = load_maze(path)
    assert maze.start.heading == pytest.approx(math.radians(135))
    assert maze.walls == ((80.0, 0.0, 80.0, 160.0),)
    assert (maze.width, maze.height) == (240.0, 240.0)
    assert maze.wall_thickness == 2.0  # the default
    assert maze.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert maze.source == str(path)


def test_wall_thickness_is_read(make_maze: MakeMaze) -> None:
    assert load_maze(make_maze(wall_thickness=5)).wall_thickness == 5.0


def set_in(path: str, value: Any) -> Any:
    """An edit that sets data[a][b]... for the dotted/indexed path 'a.b' or 'walls.0.1'."""

    def edit(data: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node: Any = data
        for part in parents:
            node = node[int(part)] if part.isdigit() else node[part]
        node[int(last) if last.isdigit() else last] = value

    return edit


def delete(key: str) -> Any:
    return lambda data: data.pop(key)


def rename(section: str, key: str, new: str) -> Any:
    return lambda data: data[section].update({new: data[section].pop(key)})


SCHEMA_ERRORS = [
    (set_in("colour", "red"), "colour: unknown key"),
    (set_in("start.z", 1), "start.z: unknown key"),
    (set_in("walls", [[80, 0, 80, 160], [1, 2, 3]]), "walls[1]: expected 4 numbers, got 3"),
    (set_in("walls", [5]), "walls[0]: expected a list of 4 numbers, got an integer (5)"),
    (set_in("walls", 5), "walls: expected a list, got an integer (5)"),
    (set_in("walls.0.1", "a"), "walls[0][1]: expected a number, got a string ('a')"),
    (set_in("start.heading", True), "start.heading: expected a number, got a boolean (true)"),
    (set_in("start.heading", 400), "start.heading: must be less than or equal to 360, got an integer (400)"),
    (set_in("start.x", "40"), "start.x: expected a number, got a string ('40')"),
    (set_in("start.x", float("nan")), "start.x: must be a finite number, got a number (nan)"),
    (set_in("start", [40, 30]), "start: expected a mapping, got a list of 2"),
    (set_in("name", 5), "name: expected a string, got an integer (5)"),
    (set_in("bounds", [240, 240, 10]), "bounds: expected 2 numbers, got 3"),
    (set_in("bounds", [-5, 240]), "bounds[0]: must be greater than 0, got an integer (-5)"),
    (set_in("goal.radius", 0), "goal.radius: must be greater than 0, got an integer (0)"),
    (set_in("wall_thickness", 0), "wall_thickness: must be greater than 0, got an integer (0)"),
    (delete("goal"), "goal: missing (required)"),
    # A misspelt key is named, with the key it was meant to be, rather than reported as the one missing.
    (rename("goal", "radius", "raduis"), "goal.raduis: unknown key; did you mean radius?"),
    (rename("start", "heading", "headnig"), "start.headnig: unknown key; did you mean heading?"),
]


@pytest.mark.parametrize(("edit", "expected"), SCHEMA_ERRORS, ids=[e for _, e in SCHEMA_ERRORS])
def test_schema_errors(make_maze: MakeMaze, edit: Any, expected: str) -> None:
    path = make_maze(edit=edit)
    assert error_of(path) == f"{path}: {expected}"


GEOMETRY_ERRORS = [
    (set_in("start.x", 300), "start.x: 300 is outside bounds [0, 240]"),
    (set_in("goal.y", -1), "goal.y: -1 is outside bounds [0, 240]"),
    (set_in("walls.0.3", 250), "walls[0][3]: 250 is outside bounds [0, 240]"),
    (set_in("walls", [[80, 0, 80, 160], [10, 10, 10, 10]]), "walls[1]: wall has zero length"),
    (set_in("start.x", 85), "start: (85, 30) is 5 cm from walls[0]; the robot's centre needs 15 cm"),
    (set_in("start.x", 5), "start: (5, 30) is 5 cm from the boundary; the robot's centre needs 15 cm"),
    # 17 cm from the wall clears the 15 cm radius, but the 35 cm long footprint facing the wall does not fit.
    (set_in("start", {"x": 63, "y": 100, "heading": 0}), "start: the robot's body at heading 0° overlaps walls[0]"),
    (set_in("goal", {"x": 80, "y": 100, "radius": 25}), "goal: centre (80, 100) is inside walls[0]"),
    (set_in("goal", {"x": 40, "y": 50, "radius": 25}),
     "start: (40, 30) is inside the goal circle (20 cm from its centre, radius 25): every episode would end before its first step"),
    (
        set_in("walls", [[80, 0, 80, 240]]),
        "goal: cannot be reached from the start: the robot needs gaps of 28 cm between walls",
    ),
]


@pytest.mark.parametrize(("edit", "expected"), GEOMETRY_ERRORS, ids=[e for _, e in GEOMETRY_ERRORS])
def test_geometry_errors(make_maze: MakeMaze, edit: Any, expected: str) -> None:
    path = make_maze(edit=edit)
    assert error_of(path) == f"{path}: {expected}"


def test_body_check_uses_the_heading(make_maze: MakeMaze) -> None:
    # The pose rejected above, turned 90°, leaves 80 - 63 - 14 - 1 = 2 cm to the wall's face.
    load_maze(make_maze(start={"x": 63, "y": 100, "heading": 90}))


@pytest.mark.parametrize(("gap", "ok"), [(20, False), (27, False), (32, True), (40, True)])
def test_reachability_respects_the_robot_width(make_maze: MakeMaze, gap: float, ok: bool) -> None:
    """A wall leaving a gap at the top: the 28 cm wide footprint fits through 32 cm, not 27 cm."""
    path = make_maze(walls=[[80, 0, 80, 240 - gap]])
    if ok:
        load_maze(path)
    else:
        assert error_of(path).endswith("goal: cannot be reached from the start: the robot needs gaps of 28 cm between walls")


def test_source_is_the_path_as_given(make_maze: MakeMaze, monkeypatch: pytest.MonkeyPatch) -> None:
    path = make_maze(colour="red")
    monkeypatch.chdir(path.parent)
    assert error_of("bad.yaml") == "bad.yaml: colour: unknown key"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("name: a\nbounds: [240, 240\n", "YAML syntax error at line 3, column 1: expected ',' or ']', but got '<stream end>'"),
        ("name: a\n  x: 1\n", "YAML syntax error at line 2, column 4: mapping values are not allowed here"),
        ("name: a\nname: b\n", "YAML syntax error at line 2, column 1: duplicate key 'name'"),
        ("", "the file is empty"),
        ("- 1\n- 2\n", "expected a mapping of maze keys, got a list of 2"),
    ],
)
def test_file_level_errors(tmp_path: Path, text: str, expected: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert error_of(path) == f"{path}: {expected}"


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    assert error_of(path) == f"{path}: no such file"
