"""Small configs for sweep tests: maze 1 with too few steps to get there (never solved) and an open
maze (solved at once)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ..support.runs import log_rows

REPO = Path(__file__).resolve().parents[2]
OPEN_MAZE = (
    "name: open\ndescription: goal ahead\nbounds: [240, 240]\nwalls: []\n"
    "start: {x: 40, y: 120, heading: 0}\ngoal: {x: 100, y: 114, radius: 25}\n"
)
SMALL = ["--set", "gp.population=12", "--set", "gp.parents=10", "--set", "gp.offspring=16", "--set", "gp.elite=3",
         "--set", "evolution.validation.trials=10"]
OVERRIDES = {"gp.population": 12, "gp.parents": 10, "gp.offspring": 16, "gp.elite": 3, "evolution.validation.trials": 10}


GENERATIONS = 5


def sweep_args(configs: list[str], out: Path, *extra: str) -> list[str]:
    """``dogbot sweep`` of the small configs, seeds 0 and 1."""
    return ["sweep", *configs, "--seeds", "0-1", "--out", str(out), "--generations", str(GENERATIONS), *SMALL, *extra]


@pytest.fixture(scope="session")
def configs(tmp_path_factory) -> list[str]:
    """Two config files, named maze1 and open."""
    directory = tmp_path_factory.mktemp("configs")
    (directory / "open-maze.yaml").write_text(OPEN_MAZE)
    # 20 steps of 10 cm cannot cover maze 1's 378 cm: never solved, however lucky.
    (directory / "maze1.yaml").write_text(f"maze: {REPO / 'mazes' / 'maze1.yaml'}\nepisode: {{max_steps: 20}}\n")
    (directory / "open.yaml").write_text("maze: open-maze.yaml\n")
    return [str(directory / "maze1.yaml"), str(directory / "open.yaml")]


@pytest.fixture(scope="session")
def reference(configs, tmp_path_factory) -> Path:
    """An uninterrupted sweep: 2 configs x 2 seeds on 2 local workers (shared: tests only read it)."""
    from click.testing import CliRunner

    from dogbot.cli import main

    out = tmp_path_factory.mktemp("sweep") / "whole"
    result = CliRunner().invoke(main, sweep_args(configs, out, "--workers", "2", "--quiet"))
    assert result.exit_code == 0, result.output
    assert "4 runs: 2 solved, 2 not solved (4 run now, 0 already done)" in result.output
    return out


def run_results(sweep: Path) -> dict[str, tuple]:
    """Every run's log rows and best program (None before its first generation is done), by <config>/seed-<n>."""
    found = {}
    for checkpoint in sorted(sweep.glob("*/seed-*/checkpoint.json")):
        folder = checkpoint.parent
        state = json.loads(checkpoint.read_text())
        best = folder / "best.json"  # a run killed in generation 0 has a checkpoint but no best program yet
        found[f"{folder.parent.name}/{folder.name}"] = (
            state["finished"], log_rows(folder), json.loads(best.read_text()) if best.exists() else None)
    return found
