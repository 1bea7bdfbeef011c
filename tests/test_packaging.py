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
    for folder in ("firmware", "mazes", "configs"):
        shutil.copytree(REPO / folder, source / folder, ignore=shutil.ignore_patterns("obj"))
    (source / "firmware" / "brain.s").write_text("; a program added later\n")
    (source / "firmware" / "build" / "brain.s19").write_text("S9030000FC\n")
    (source / "firmware" / "obj").mkdir()
    (source / "firmware" / "obj" / "scratch.o").write_text("")
    setup = _setup_module()
    written = setup.copy_shipped(source, tmp_path / "wheel" / "dogbot" / "_shipped")
    names = {p.relative_to(tmp_path / "wheel" / "dogbot" / "_shipped").as_posix() for p in written}
    expected = {p.relative_to(REPO).as_posix() for folder in ("firmware", "mazes", "configs")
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
    with pytest.raises(ConfigError, match=r"^nope: no such config file, and no shipped config of that name \(shipped: all-mazes, generalist, maze1, "):
        resources.resolve_config("nope")
    result = CliRunner().invoke(main, ["evolve", "maze1", "--generations", "0", "--out", "run", "-q", "--workers", "1",
                                       "--set", "gp.population=8", "--set", "gp.parents=6", "--set", "gp.offspring=8",
                                       "--set", "gp.elite=2"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "run" / "maze.yaml").read_bytes() == (REPO / "mazes" / "maze1.yaml").read_bytes()


def test_init_copies_the_examples_and_keeps_what_is_there(tmp_path: Path) -> None:
    (tmp_path / "p" / "configs").mkdir(parents=True)
    (tmp_path / "p" / "configs" / "maze1.yaml").write_text("mine")
    result = CliRunner().invoke(main, ["init", str(tmp_path / "p")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "p" / "configs" / "maze1.yaml").read_text() == "mine"
    assert f"kept {tmp_path / 'p' / 'configs' / 'maze1.yaml'} (already there)" in result.output
    assert (tmp_path / "p" / "mazes" / "maze3.yaml").read_bytes() == (REPO / "mazes" / "maze3.yaml").read_bytes()
    assert (tmp_path / "p" / "configs" / "maze2.yaml").read_bytes() == (REPO / "configs" / "maze2.yaml").read_bytes()


def test_the_firmware_build_reads_the_shipped_folder() -> None:
    from dogbot.flash import build

    assert build.FIRMWARE_DIR == resources.shipped("firmware") and (build.FIRMWARE_DIR / "legs.s").is_file()


def test_pymunk_is_bounded_where_the_code_relies_on_its_api() -> None:
    text = (REPO / "pyproject.toml").read_text()
    assert '"pymunk>=7,<8"' in text
    pins = dict(line.split("==") for line in (REPO / "constraints.txt").read_text().splitlines()
                if line and not line.startswith("#"))
    assert pins["pymunk"].startswith("7.") and {"numpy", "deap", "pymunk", "matplotlib"} <= set(pins)
