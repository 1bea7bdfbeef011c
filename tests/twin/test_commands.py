"""`dogbot twin gaits` and `dogbot twin show`, cut down: the files they write and their errors."""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import RobotConfig
from dogbot.twin.gaits import measure
from dogbot.twin.settings import PAPER_FIT, TwinSettings

KEYS = {"dx", "dy", "dyaw", "dx_sd", "dy_sd", "dyaw_sd", "max_roll_deg", "max_pitch_deg", "falls", "drag",
        "side_reach_cm", "front_reach_cm"}


def test_gaits_writes_the_issue_json_and_a_usable_gait_block(tmp_path: Path) -> None:
    out, table = tmp_path / "gait.yaml", tmp_path / "gait.json"
    result = CliRunner().invoke(main, ["twin", "gaits", "--cycles", "2", "--seeds", "1", "--behaviour", "LEFT",
                                       "--behaviour", "BACK", "--out", str(out), "--json", str(table)])
    assert result.exit_code == 0, result.output
    figures = json.loads(table.read_text())
    assert list(figures) == ["LEFT", "BACK"] and all(set(f) == KEYS for f in figures.values())
    gait = RobotConfig.model_validate(yaml.safe_load(out.read_text())["robot"]).gait
    assert gait.LEFT.turn > 0.15 and gait.BACK.step < 0  # the twin's figures, not the defaults
    assert gait.FORW.step == 12.0  # behaviours not measured keep their defaults
    assert "LEFT" in result.output and "drag" in result.output
    # The default twin's sprawled feet stand outside the side bars, and the table says so.
    assert "the touch bars reach 12.4 cm to the side and 15.9 cm ahead" in result.output
    assert "cm past the side bars" in result.output and "cm past the front bar" in result.output


def test_gaits_refuses_non_twin_keys_without_a_config() -> None:
    result = CliRunner().invoke(main, ["twin", "gaits", "--set", "gp.population=3"])
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == ["Error: --set: gp.population: without a CONFIG only twin.* keys can be set"]


def test_show_draws_a_behaviour(tmp_path: Path) -> None:
    out = tmp_path / "left.png"
    result = CliRunner().invoke(main, ["twin", "show", "--behaviour", "LEFT", "--cycles", "2", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes().startswith(b"\x89PNG")
    assert "turned +" in result.output


def test_the_paper_fit_drifts_right_as_the_paper_measured() -> None:
    """PAPER_FIT's trims turn the straight nominal FORW into the paper's drift to the right,
    -0.123 rad per cycle (docs/twin.md: its step stays 10 cm, the paper measured 12)."""
    nominal = measure(TwinSettings(), behaviours=("FORW",), cycles=10, seeds=2)["FORW"].summary()
    fitted = measure(TwinSettings.model_validate({"trim": PAPER_FIT}), behaviours=("FORW",), cycles=10, seeds=2)["FORW"].summary()
    assert abs(nominal["dyaw"]) < 0.04
    assert -0.16 <= fitted["dyaw"] <= -0.085
    assert fitted["dx"] >= 8.0
