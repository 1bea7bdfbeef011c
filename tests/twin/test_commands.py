"""`dogbot twin gaits` and `dogbot twin show`, cut down: the files they write and their errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import RobotConfig
from dogbot.twin.gaits import measure
from dogbot.twin.model import build_model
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
    assert gait.FORW == RobotConfig().gait.FORW  # behaviours not measured keep their defaults
    assert "LEFT" in result.output and "drag" in result.output
    # The bars ring the default twin's feet; hips moved out put the feet past them, and the table says so.
    assert "the touch bars reach 14.9 cm to the side and 18.4 cm ahead" in result.output
    assert "past the" not in result.output
    wide = CliRunner().invoke(main, ["twin", "gaits", "--cycles", "2", "--seeds", "1", "--behaviour", "LEFT",
                                     "--set", "twin.leg.hip_y=4", "--set", "twin.leg.hip_x=15"])
    assert wide.exit_code == 0, wide.output
    assert "cm past the side bars" in wide.output and "cm past the front bar" in wide.output


def test_gaits_writes_each_robots_spread_and_the_spread_between_robots(tmp_path: Path) -> None:
    """Each noise seed is a robot: with several, the block sets the build spreads too."""
    out = tmp_path / "gait.yaml"
    result = CliRunner().invoke(main, ["twin", "gaits", "--cycles", "3", "--seeds", "3", "--behaviour", "FORW", "--out", str(out)])
    assert result.exit_code == 0, result.output
    forw = RobotConfig.model_validate(yaml.safe_load(out.read_text())["robot"]).gait.FORW
    assert "over 3 robots" in out.read_text()
    assert forw.build_step_sd > 0 and forw.turn_sd > 0  # (3 robots of 3 cycles: the turn's build spread may estimate 0)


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


def test_gaits_with_a_behaviour_that_always_falls_writes_nothing(tmp_path: Path) -> None:
    # Servos too weak to hold the robot up: every FORW cycle falls, so there is no motion to fit.
    out, table = tmp_path / "gait.yaml", tmp_path / "gait.json"
    result = CliRunner().invoke(main, ["twin", "gaits", "--cycles", "2", "--seeds", "1", "--behaviour", "FORW",
                                       "--set", "twin.servo.torque_nm=0.02", "--out", str(out), "--json", str(table)])
    assert result.exit_code == 1, result.output
    last = result.output.strip().splitlines()[-1]
    assert last.startswith("Error: the twin defaults: FORW: 0 cycles without a fall (")
    assert "Traceback" not in result.output and not out.exists() and not table.exists()


def test_show_adds_up_a_turn_past_half_a_revolution(tmp_path: Path) -> None:
    # Seven LEFT cycles turn about 3.8 rad; the wrapped headings' difference would say -2.5.
    result = CliRunner().invoke(main, ["twin", "show", "--behaviour", "LEFT", "--cycles", "7",
                                       "--out", str(tmp_path / "left.png")])
    turned = float(result.output.split("turned ")[1].split(" rad")[0])
    assert 3.2 < turned < 4.4, result.output


def test_a_stack_heavier_than_the_body_is_one_line() -> None:
    result = CliRunner().invoke(main, ["twin", "gaits", "--set", "twin.body.stack_mass=2.0"])
    assert result.exit_code == 1, result.output
    assert result.output.strip().splitlines() == [
        "Error: --set: twin.body.stack_mass: must be less than body.mass (1 kg), of which it is a part"]


def test_a_timestep_that_does_not_divide_the_servo_frame_is_refused() -> None:
    with pytest.raises(ValueError, match="must divide the 20 ms servo frame into whole steps"):
        TwinSettings.model_validate({"timestep": 0.003})
    assert TwinSettings.model_validate({"timestep": 0.004}).timestep == 0.004


def test_no_stack_keeps_the_robots_mass() -> None:
    for body in ({}, {"stack_height": 0}):
        model = build_model(TwinSettings.model_validate({"body": body})).model
        assert float(model.body_mass.sum()) == pytest.approx(1.5, abs=1e-4), body
