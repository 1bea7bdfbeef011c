"""Bad sweep input is refused in one line before anything is written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot.cli import main

from .conftest import REPO, SMALL, sweep_args

MAZE1_CONFIG = str(REPO / "configs" / "maze1.yaml")


@pytest.mark.parametrize("seeds, says", [
    ("0-1000000000", "range '0-1000000000' holds 1000000001 seeds; a sweep takes at most 10000"),
    ("-1", "'-1' is not a seed or a range (seeds are whole numbers >= 0; a range is FIRST-LAST)"),
])
def test_seed_lists_are_bounded_and_explained(tmp_path: Path, seeds: str, says: str) -> None:
    result = CliRunner().invoke(main, ["sweep", MAZE1_CONFIG, "--seeds", seeds, "--out", str(tmp_path / "s")])
    assert result.exit_code == 2
    assert says in result.output
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize("name", ["../../escaped", "ünï cöde"])
def test_a_name_that_is_not_one_folder_name_is_refused_by_sweep_and_evolve(tmp_path: Path, name: str) -> None:
    config = tmp_path / "c.yaml"
    config.write_text(f"name: {name!r}\nmaze: {REPO / 'mazes' / 'maze1.yaml'}\n")
    expected = f"Error: {config}: name: {name!r} cannot name a folder"
    for args in (["sweep", str(config), "--seeds", "0", "--out", str(tmp_path / "s")],
                 ["evolve", str(config), "--out", str(tmp_path / "e")]):
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 1 and result.output.startswith(expected), result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml"]


def test_a_bad_set_value_is_refused_even_when_generations_replaces_it(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["sweep", MAZE1_CONFIG, "--seeds", "0", "--out", str(tmp_path / "s"),
                                       "--generations", "1", "--set", "evolution.generations=abc"])
    assert result.exit_code == 1
    assert result.output == "Error: --set: evolution.generations: expected an integer, got a string ('abc')\n"
    assert not (tmp_path / "s").exists()


def test_a_mismatch_names_the_options_the_user_typed(configs: list[str], reference: Path) -> None:
    args = sweep_args(configs, reference, "--quiet")
    args[args.index("--generations") + 1] = "3"
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 1
    given = ("--set evolution.validation.trials=10 --set gp.elite=3 --set gp.offspring=16 --set gp.parents=10 "
             "--set gp.population=12")
    assert f"this sweep was started with {given} --generations 5; this call gives {given} --generations 3." in result.output
    bare = CliRunner().invoke(main, ["sweep", *configs, "--seeds", "0", "--out", str(reference), "--quiet"])
    assert "this call gives no --set or --generations." in bare.output


def test_workers_beyond_the_cores_are_capped_with_a_warning(configs: list[str], reference: Path) -> None:
    result = CliRunner().invoke(main, sweep_args(configs, reference, "--workers", "1000", "--quiet"))
    assert result.exit_code == 0, result.output
    cores = len(os.sched_getaffinity(0))
    assert result.output.startswith(f"warning: 1000 workers asked for, this machine has {cores} cores; using {cores}\n")


def test_a_scheduler_without_dask_is_one_line_and_leaves_no_sweep_folder(tmp_path: Path) -> None:
    missing = tmp_path / "lib" / "distributed"
    missing.mkdir(parents=True)
    (missing / "__init__.py").write_text('raise ModuleNotFoundError("No module named \'distributed\'", name="distributed")\n')
    out = tmp_path / "s"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path / "lib"), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, "-m", "dogbot", "sweep", MAZE1_CONFIG, "--seeds", "0", "--out", str(out),
                           "--scheduler", "tcp://127.0.0.1:8786", *SMALL], env=env, capture_output=True, text=True,
                          timeout=60, cwd=REPO)
    assert done.returncode == 1
    assert done.stderr == "Error: the dask backend needs Dask: pip install -e '.[cluster]' (from a wheel: 'dogbot[cluster]')\n"
    assert not out.exists()


def test_piped_progress_prints_a_line_per_finished_run(configs: list[str], tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "dogbot", *sweep_args(configs[1:], tmp_path / "s", "--workers", "1")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    ends = [line for line in lines if line.startswith("runs ")]  # (a slow machine may add a 30 s line between)
    assert ends[0].startswith("runs 1/2 done (50%), 1 solved") and ends[-1].startswith("runs 2/2 done (100%), 2 solved")
    assert lines[len(ends)] == "2 runs: 2 solved, 0 not solved (2 run now, 0 already done)"


def test_counts_agree_with_their_nouns() -> None:
    from dogbot.study.sweep import SweepResult

    assert SweepResult(runs=1, solved=1, computed=1).summary(Path("s")).startswith("1 run: 1 solved, 0 not solved")
    assert SweepResult(runs=3).summary(Path("s")).startswith("3 runs: ")


def test_a_changed_maze_family_or_a_damaged_manifest_is_one_line_on_the_next_call(tmp_path: Path) -> None:
    """A family has no maze files to hash: its settings are compared as the config's other keys."""
    import json

    import yaml

    from ..evolve.test_family import family_config

    path = family_config(tmp_path)
    out = tmp_path / "s"
    args = ["sweep", str(path), "--seeds", "0", "--out", str(out), "--workers", "1", "--generations", "0", "-q"]
    first = CliRunner().invoke(main, args)
    assert first.exit_code == 0, first.output
    assert CliRunner().invoke(main, args).exit_code == 0  # unchanged: nothing to do
    data = yaml.safe_load(path.read_text())
    data["maze"]["cols"] = [4, 5]
    path.write_text(yaml.safe_dump(data))
    changed = CliRunner().invoke(main, args)
    assert changed.exit_code == 1
    assert changed.output.startswith(f"Error: {out / 'family' / 'seed-0' / 'config.yaml'}: maze.cols: differs from {path}")
    manifest = json.loads((out / "sweep.json").read_text())
    manifest["seeds"] = ["a"]
    (out / "sweep.json").write_text(json.dumps(manifest))
    damaged = CliRunner().invoke(main, args)
    assert damaged.output == f"Error: {out / 'sweep.json'}: seeds[0]: expected a whole number >= 0, got 'a'\n"
