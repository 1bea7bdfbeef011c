"""The README and docs/maze-format.md say what the code does: every command, the report's columns,
the shipped mazes' sizes and paths, the format example, and the two kinds of error."""

from __future__ import annotations

import re
from pathlib import Path

import click
import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.maze.freespace import geodesic_distance_field
from dogbot.maze.loader import load_maze
from dogbot.study.report import HEADER

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text(encoding="utf-8")
MAZE_FORMAT = (REPO / "docs" / "maze-format.md").read_text(encoding="utf-8")


def command_paths(group: click.Group, prefix: str = "") -> list[str]:
    paths = []
    for name, command in group.commands.items():
        paths.append(prefix + name)
        if isinstance(command, click.Group):
            paths += command_paths(command, prefix + name + " ")
    return paths


def table_rows(text: str, header_start: str) -> list[list[str]]:
    """The cells of each row of the Markdown table whose header begins with ``header_start``."""
    lines = text[text.index(header_start):].split("\n\n")[0].splitlines()
    return [[cell.strip() for cell in line.strip().strip("|").split("|")] for line in lines]


def test_ci_runs_the_readmes_set_up_commands_test_line_verbatim() -> None:
    """CI runs what the README tells a new user to type: its second command, unchanged."""
    set_up = README.split("```sh\n", 1)[1].split("```", 1)[0].splitlines()
    assert len(set_up) == 2 and set_up[1].endswith("python -m pytest -q -n auto")
    ci_lines = (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert set_up[1] in ci_lines


def test_the_command_table_lists_every_command() -> None:
    listed = [row[0] for row in table_rows(README, "| command | what it does |")[2:]]
    for path in command_paths(main):
        if isinstance(main.commands.get(path), click.Group):
            continue  # ``maze``: its subcommands are listed
        assert any(cell.startswith(f"`dogbot {path} ") or cell == f"`dogbot {path}`" for cell in listed), path
    assert any("calibrate" in cell and "--port sim" in cell for cell in listed)


def test_the_results_table_has_only_the_reports_columns_in_its_order() -> None:
    header = table_rows(README, "| config | runs | solved |")[0]
    assert [column for column in HEADER if column in header] == header


@pytest.mark.parametrize("document", ["README.md", "docs/maze-format.md"])
def test_the_shipped_maze_tables_give_the_real_sizes_and_shortest_paths(document: str) -> None:
    text = README if document == "README.md" else MAZE_FORMAT
    rows = [line for line in text.splitlines() if re.match(r"\| `mazes/maze\d(-uturn)?\.yaml`", line)]
    assert len(rows) == len(list((REPO / "mazes").glob("*.yaml")))  # every shipped maze
    for row in rows:
        cells = [cell.strip() for cell in row.strip("|").split("|")]
        maze = load_maze(REPO / cells[0].strip("`"))
        size = re.search(r"(\d+) x (\d+)", row)
        if size:  # the README's table gives no sizes
            assert (float(size[1]), float(size[2])) == (maze.width, maze.height), row
        shortest = float(re.search(r"(\d+) cm", cells[-1])[1])  # type: ignore[index]
        field = geodesic_distance_field(maze)
        assert shortest == pytest.approx(field.distance(maze.start.x, maze.start.y), abs=1), row


def test_the_format_example_loads_and_is_not_taken_for_a_shipped_maze(tmp_path: Path) -> None:
    example = re.search(r"```yaml\n(.*?)```", MAZE_FORMAT, re.S)[1]  # type: ignore[index]
    path = tmp_path / "example.yaml"
    path.write_text(example)
    maze = load_maze(path)
    for shipped in (REPO / "mazes").glob("*.yaml"):
        if yaml.safe_load(shipped.read_text())["name"] == maze.name:
            assert load_maze(shipped).all_walls() == maze.all_walls(), f"{maze.name} is not {shipped.name}"


def test_the_readme_tells_usage_errors_from_input_errors(tmp_path: Path) -> None:
    usage = CliRunner().invoke(main, ["evolve", "--bogus"])
    assert usage.exit_code == 2
    assert len([line for line in usage.output.splitlines() if line]) == 3
    wrong = CliRunner().invoke(main, ["replay", str(tmp_path / "missing.json")])
    assert wrong.exit_code == 1 and wrong.output.count("\n") == 1
    said = " ".join(README.split())
    assert "are one line, `Error: <file>: <key path>: <what is wrong>`, with exit code 1" in said
    assert "click's usage errors: three lines" in said and "with exit code 2" in said
