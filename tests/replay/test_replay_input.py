"""Damaged or misnamed program records: one line naming the file and key, never a traceback."""

from __future__ import annotations

import json
import os
import shutil
import threading
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot.cli import main


@pytest.mark.parametrize("seed, says", [
    (-5, "expected a whole number >= 0, got an integer (-5); fix it or give --seed"),
    ("abc", "expected a whole number >= 0, got a string ('abc'); fix it or give --seed"),
    (True, "expected a whole number >= 0, got a boolean (true); fix it or give --seed"),
])
def test_a_bad_stored_seed_is_one_line(best_json: Path, tmp_path: Path, seed: object, says: str) -> None:
    record = json.loads(best_json.read_text())
    record["seed"] = seed
    damaged = tmp_path / "best.json"
    damaged.write_text(json.dumps(record))
    shutil.copy(best_json.parent / "maze.yaml", tmp_path)
    result = CliRunner().invoke(main, ["replay", str(damaged)])
    assert result.exit_code == 1
    assert result.output == f"Error: {damaged}: seed: {says}\n"


def test_an_entry_number_on_a_best_json_says_it_holds_one_program(best_json: Path) -> None:
    assert CliRunner().invoke(main, ["replay", f"{best_json}#0"]).exit_code == 0
    result = CliRunner().invoke(main, ["replay", f"{best_json}#5"])
    assert result.output == (f"Error: {best_json}: a best.json holds one program (#0, or no #); "
                             "#5 picks an entry of a hall_of_fame.json\n")


def test_an_unknown_picture_extension_is_refused_before_the_episode(best_json: Path, tmp_path: Path) -> None:
    out = tmp_path / "path.bmp"
    result = CliRunner().invoke(main, ["replay", str(best_json), "-o", str(out)])
    assert result.exit_code == 1
    assert result.output == f"Error: {out}: cannot write a .bmp picture; use one of .png, .svg, .pdf, .jpg, .jpeg, .gif\n"


REPO = Path(__file__).resolve().parents[2]


def _replay(*args: object):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(main, ["replay", *map(str, args)])


def test_a_run_folder_stands_for_its_best_json(best_json: Path) -> None:
    result = _replay(best_json.parent)
    assert result.exit_code == 0, result.output
    assert f"replaying {best_json} on the simulator" in result.output
    assert "reproduces the stored episode fitness" in result.output
    empty = best_json.parent / "empty"
    empty.mkdir()
    result = _replay(empty)
    assert result.exit_code == 1
    assert result.output == f"Error: {empty}: a folder without best.json: not a run folder, or its run has not finished generation 0\n"


def test_a_best_json_out_of_its_folder_asks_for_its_maze(best_json: Path, tmp_path: Path) -> None:
    copy = tmp_path / "best.json"
    shutil.copy(best_json, copy)
    result = _replay(copy)
    assert result.exit_code == 1
    assert result.output == (f"Error: {copy}: config.maze: {tmp_path / 'maze.yaml'}: no such maze file; the program was "
                             "evolved on maze1: put its maze file there, or give --maze\n")
    for maze in ("maze1", REPO / "mazes" / "maze1.yaml"):  # a shipped name or a file
        result = _replay(copy, "--maze", maze)
        assert result.exit_code == 0, result.output
        assert "reproduces the stored episode fitness" in result.output  # the same maze: the same episode


def test_a_program_beside_another_maze_names_both(best_json: Path, tmp_path: Path) -> None:
    shutil.copy(best_json, tmp_path / "best.json")
    shutil.copy(REPO / "mazes" / "maze2.yaml", tmp_path / "maze.yaml")
    result = _replay(tmp_path / "best.json")
    assert result.exit_code == 1
    assert result.output == (f"Error: {tmp_path / 'best.json'}: maze.name: {tmp_path / 'maze.yaml'} is maze2, but the "
                             "program was evolved on maze1: put maze1's maze file there, or give --maze\n")
    result = _replay(tmp_path / "best.json", "--maze", "maze2")
    assert result.exit_code == 0, result.output
    assert "the stored episode fitness" not in result.output  # another maze: nothing to compare with


@pytest.mark.parametrize("file, says", [
    ("configs/maze1.yaml", "a config, not a program: evolve one with dogbot evolve {path}, then give its run folder "
                           "or best.json"),
    ("mazes/maze1.yaml", "a maze, not a program (give it with --maze); a program is a best.json, hall_of_fame.json#N "
                         "or a run folder"),
])
def test_a_yaml_file_is_named_for_what_it_is(file: str, says: str) -> None:
    path = REPO / file
    result = _replay(path)
    assert result.exit_code == 1
    assert result.output == f"Error: {path}: {says.format(path=path)}\n"


def test_an_entry_number_out_of_range_says_entries_count_from_0(best_json: Path) -> None:
    hall = best_json.parent / "hall_of_fame.json"
    entries = len(json.loads(hall.read_text())["entries"])
    result = _replay(f"{hall}#{entries}")
    assert result.exit_code == 1
    assert result.output == (f"Error: {hall}: entry {entries} does not exist: the file has {entries}, numbered from 0 "
                             f"(#0 to #{entries - 1})\n")


@pytest.mark.parametrize("port, says", [
    ("simulator", "simulator: no such port; --port takes /dev/parportN, sim, brain-sim or twin"),
    ("/dev/ttyDOGBOT-NONE", "/dev/ttyDOGBOT-NONE: no such port; --port takes /dev/parportN, sim, brain-sim or twin"),
    ("/dev/parport97", "/dev/parport97: no such port (is the ppdev module loaded? try: sudo modprobe ppdev)"),
])
def test_a_port_that_is_not_there_lists_the_ports_or_hints_at_ppdev(best_json: Path, port: str, says: str) -> None:
    result = _replay(best_json, "--port", port)
    assert result.exit_code == 1
    assert result.output == f"Error: {says}\n"


def test_a_run_folder_with_a_hash_in_its_name_is_itself(best_json: Path, tmp_path: Path) -> None:
    # evolve --out 'o#1' prints "next: dogbot replay 'o#1/best.json'": that command must work.
    folder = tmp_path / "o#1"
    shutil.copytree(best_json.parent, folder)
    for spec in (folder, folder / "best.json"):
        result = CliRunner().invoke(main, ["replay", str(spec)])
        assert result.exit_code == 0, result.output
    result = CliRunner().invoke(main, ["replay", f"{folder / 'best.json'}#0"])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("number", ["²", "١", "-1"])
def test_an_entry_number_is_ascii_digits(best_json: Path, number: str) -> None:
    result = CliRunner().invoke(main, ["replay", f"{best_json}#{number}"])
    assert result.exit_code == 1
    assert result.output == f"Error: {best_json}: entry number must be a non-negative integer, got {number!r}\n"


def test_a_stored_episode_fitness_that_is_not_a_number_is_a_note(best_json: Path, tmp_path: Path) -> None:
    record = json.loads(best_json.read_text())
    record["episode_fitness"] = "x"
    damaged = tmp_path / "best.json"
    damaged.write_text(json.dumps(record))
    shutil.copy(best_json.parent / "maze.yaml", tmp_path)
    result = CliRunner().invoke(main, ["replay", str(damaged)])
    assert result.exit_code == 0, result.output
    assert f"note: {damaged}: episode_fitness: not a number ('x'); nothing to compare with" in result.output


def test_a_trace_into_a_fifo_or_through_a_symlink_is_refused(best_json: Path, tmp_path: Path) -> None:
    # A FIFO blocked the open for good (only kill -9 ended it); a symlink wrote elsewhere.
    fifo, target, link = tmp_path / "fifo", tmp_path / "target.txt", tmp_path / "link.txt"
    os.mkfifo(fifo)
    target.write_text("kept\n")
    link.symlink_to(target)
    for trace, says in ((fifo, "exists and is not a regular file"), (link, "is a symlink")):
        results: list = []
        args = ["replay", str(best_json), "--port", "sim", "--sim-speed", "0", "--trace", str(trace)]
        # In a daemon thread: a regression blocks in open(), and must fail the test, not hang it.
        runner = threading.Thread(target=lambda: results.append(CliRunner().invoke(main, args)), daemon=True)
        runner.start()
        runner.join(60)
        assert results, f"replay --trace {trace.name} still running after 60 s"
        result = results[0]
        assert result.exit_code == 1, result.output
        assert result.output.startswith(f"Error: {trace}: {says}"), result.output
    assert target.read_text() == "kept\n"


@pytest.mark.parametrize("speed", ["nan", "1e-300"])
def test_a_sim_speed_that_is_not_a_number_or_near_zero_is_a_usage_error(best_json: Path, speed: str) -> None:
    result = CliRunner().invoke(main, ["replay", str(best_json), "--port", "sim", "--sim-speed", speed, "--steps", "2"])
    assert result.exit_code == 2
    assert result.output.strip().splitlines()[-1] == (
        f"Error: Invalid value for '--sim-speed': {speed}: expected 0 (no waiting) or 0.001 to 1e6")
