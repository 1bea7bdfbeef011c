"""What a wheel carries and how an installed dogbot finds it (the full wheel install runs in .ci/wheel)."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot import resources
from dogbot.cli import main
from dogbot.errors import ConfigError

REPO = Path(__file__).resolve().parents[1]


def _setup_module():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("dogbot_setup", REPO / "setup.py")
    module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(module)  # type: ignore[union-attr]
    return module


def test_the_wheel_copies_every_file_of_the_shipped_folders_new_ones_too(tmp_path: Path) -> None:
    source = tmp_path / "src"
    setup = _setup_module()
    assert set(setup.SHIPPED) == set(resources.FOLDERS)
    for folder in setup.SHIPPED:
        shutil.copytree(REPO / folder, source / folder, ignore=shutil.ignore_patterns("obj"))
    (source / "firmware" / "brain.s").write_text("; a program added later\n")
    (source / "firmware" / "build" / "brain.s19").write_text("S9030000FC\n")
    (source / "firmware" / "obj").mkdir()
    (source / "firmware" / "obj" / "scratch.o").write_text("")
    written = setup.copy_shipped(source, tmp_path / "wheel" / "dogbot" / "_shipped")
    names = {p.relative_to(tmp_path / "wheel" / "dogbot" / "_shipped").as_posix() for p in written}
    expected = {p.relative_to(REPO).as_posix() for folder in setup.SHIPPED
                for p in (REPO / folder).rglob("*") if p.is_file() and "obj" not in p.parts}
    assert expected | {"firmware/brain.s", "firmware/build/brain.s19"} == names


def test_an_installed_copy_is_found_through_importlib_resources(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    installed = tmp_path / "site-packages" / "dogbot"
    shutil.copytree(REPO / "configs", installed / "_shipped" / "configs")
    monkeypatch.setattr(resources.importlib.resources, "files", lambda package: installed)
    assert resources.shipped("configs") == installed / "_shipped" / "configs"
    assert resources.shipped("mazes") == REPO / "mazes"  # not installed: the checkout's


def test_a_shipped_config_resolves_by_name_and_finds_its_maze(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert resources.resolve_config("maze1") == REPO / "configs" / "maze1.yaml"
    assert resources.resolve_config("maze2.yaml") == REPO / "configs" / "maze2.yaml"
    assert resources.resolve_config("paper/maze1") == REPO / "configs" / "paper" / "maze1.yaml"
    with pytest.raises(ConfigError, match=r"^nope: no such config file, and no shipped config of that name \(shipped: all-mazes, generalist, generalist-posts, maze1, "):
        resources.resolve_config("nope")
    result = CliRunner().invoke(main, ["evolve", "maze1", "--generations", "0", "--out", "run", "-q", "--workers", "1",
                                       "--set", "gp.population=8", "--set", "gp.parents=6", "--set", "gp.offspring=8",
                                       "--set", "gp.elite=2"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "run" / "maze.yaml").read_bytes() == (REPO / "mazes" / "maze1.yaml").read_bytes()


def test_a_shipped_staged_config_points_to_init_not_into_the_installed_package(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    installed = tmp_path / "site-packages" / "dogbot"
    for folder in ("configs", "mazes"):
        shutil.copytree(REPO / folder, installed / "_shipped" / folder)
    monkeypatch.setattr(resources.importlib.resources, "files", lambda package: installed)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, ["evolve", "maze3-staged"])
    config = installed / "_shipped" / "configs" / "maze3-staged.yaml"
    hall = installed / "_shipped" / "runs" / "maze1-stage" / "hall_of_fame.json"
    assert result.exit_code == 1
    assert result.output == (f"Error: {config}: init.seed_from[0]: {hall} does not exist: it is written by an earlier "
                             "run; a shipped config cannot use runs inside the installed package; copy the examples "
                             "with dogbot init DIR, then in DIR run: dogbot evolve CONFIG --out runs/maze1-stage, "
                             "then dogbot evolve configs/maze3-staged.yaml\n")
    assert not (tmp_path / "runs").exists() and not (installed / "_shipped" / "runs").exists()


@pytest.mark.parametrize("folder, name, kind", [("configs", "maze1", "config"), ("mazes", "maze2", "maze")])
def test_one_resolver_finds_shipped_configs_and_mazes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                      folder: str, name: str, kind: str) -> None:
    monkeypatch.chdir(tmp_path)
    assert resources.resolve_shipped(folder, name) == REPO / folder / f"{name}.yaml"
    (tmp_path / f"{name}.yaml").write_text("mine")  # a file of that name here comes first
    assert resources.resolve_shipped(folder, f"{name}.yaml") == Path(f"{name}.yaml")
    with pytest.raises(ConfigError, match=rf"^nope: no such {kind} file, and no shipped {kind} of that name \(shipped: "):
        resources.resolve_shipped(folder, "nope")


def test_init_copies_the_examples_and_keeps_what_is_there(tmp_path: Path) -> None:
    (tmp_path / "p" / "configs").mkdir(parents=True)
    (tmp_path / "p" / "configs" / "maze1.yaml").write_text("mine")
    result = CliRunner().invoke(main, ["init", str(tmp_path / "p")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "p" / "configs" / "maze1.yaml").read_text() == "mine"
    assert f"kept {tmp_path / 'p' / 'configs' / 'maze1.yaml'} (already there)" in result.output
    assert (tmp_path / "p" / "mazes" / "maze3.yaml").read_bytes() == (REPO / "mazes" / "maze3.yaml").read_bytes()
    assert (tmp_path / "p" / "configs" / "maze2.yaml").read_bytes() == (REPO / "configs" / "maze2.yaml").read_bytes()


def test_init_copies_an_example_calibration_that_calibrate_reads(tmp_path: Path) -> None:
    assert CliRunner().invoke(main, ["init", str(tmp_path / "p")]).exit_code == 0
    example = tmp_path / "p" / "calibration" / "example.csv"
    assert example.read_bytes() == (REPO / "calibration" / "example.csv").read_bytes()
    result = CliRunner().invoke(main, ["calibrate", str(example), "-o", str(tmp_path / "gait.yaml")])
    assert result.exit_code == 0, result.output
    assert "FORW       10 " in result.output and (tmp_path / "gait.yaml").is_file()


def test_the_firmware_build_reads_the_shipped_folder() -> None:
    from dogbot.flash import build

    assert build.FIRMWARE_DIR == resources.shipped("firmware") and (build.FIRMWARE_DIR / "legs.s").is_file()


def test_pymunk_is_bounded_where_the_code_relies_on_its_api() -> None:
    text = (REPO / "pyproject.toml").read_text()
    assert '"pymunk>=7,<8"' in text
    pins = dict(line.split("==") for line in (REPO / "constraints.txt").read_text().splitlines()
                if line and not line.startswith("#"))
    assert pins["pymunk"].startswith("7.") and {"numpy", "deap", "pymunk", "matplotlib"} <= set(pins)
