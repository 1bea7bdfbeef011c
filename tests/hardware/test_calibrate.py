"""Calibration recovers known gait parameters; bad CSV rows are one line naming file and row."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import RobotConfig
from dogbot.errors import ConfigError
from dogbot.hardware.calibrate import COLUMNS, arc_end, calibrate, cycle_motion, wrap
from dogbot.maze.model import Goal, Maze
from dogbot.robot import Pose
from dogbot.sim.gait import GaitModel, Motion
from dogbot.sim.simulator import MazeSim

HEADER = ",".join(COLUMNS)
TRUE = GaitModel(
    {
        "FORW": Motion(step=11.0, turn=-0.10, step_sd=0.8, turn_sd=0.04),
        "BACK": Motion(step=-9.0, turn=0.07, step_sd=0.5, turn_sd=0.02),
        "LEFT": Motion(step=0.5, turn=0.30, step_sd=0.4, turn_sd=0.05),
        "RIGHT": Motion(step=-0.3, turn=-0.28, step_sd=0.4, turn_sd=0.03),
    }
)


def _csv(path: Path, rows: list[tuple]) -> Path:
    path.write_text(HEADER + "\n" + "\n".join(",".join(str(v) for v in row) for row in rows) + "\n")
    return path


def test_cycle_motion_inverts_the_arc() -> None:
    for start, step, turn in [((1.0, 2.0, 0.3), 12.0, -0.4), ((0.0, 0.0, 3.0), -8.0, 0.2), ((5.0, 5.0, -1.0), 0.0, 0.26)]:
        got_step, got_turn = cycle_motion(start, arc_end(start, step, turn))
        assert got_step == pytest.approx(step, abs=1e-9) and got_turn == pytest.approx(turn, abs=1e-12)
    # By hand: heading 90 deg, no turn, 10 cm straight up.
    assert cycle_motion((0, 0, math.pi / 2), (0, 10, math.pi / 2)) == pytest.approx((10.0, 0.0))
    assert wrap(math.radians(350) - math.radians(10)) == pytest.approx(math.radians(-20))


def _room() -> Maze:
    return Maze("room", "", 2000.0, 2000.0, (), Pose(1000.0, 1000.0, 0.0), Goal(1900.0, 1900.0, 10.0))


@pytest.mark.parametrize(("step", "turn"), [(20.0, 0.8), (-15.0, -0.6), (0.0, 0.5)])
def test_cycle_motion_reads_the_simulators_arc(step: float, turn: float) -> None:
    # Noise-free and strongly curved, so a wrong chord direction would show (cos 0.4 = 0.92).
    sim = MazeSim(_room(), GaitModel({"FORW": Motion(step, turn)}))
    before = sim.reset(0)
    after = sim.step("FORW")
    got_step, got_turn = cycle_motion(before[1:], after[1:])
    assert got_turn == pytest.approx(turn, abs=1e-9)
    assert got_step == pytest.approx(step, rel=0.01, abs=0.01)  # the simulator's 8 substeps approximate the arc


def test_fit_recovers_the_simulators_gait(tmp_path: Path) -> None:
    """Observations measured on the simulator itself, in an empty room: the fit
    gives back the gait model it walked with, within the stated uncertainty."""
    sim = MazeSim(_room(), TRUE)
    rng = np.random.default_rng(7)
    rows = []
    sim.reset(1)
    for i in range(800):
        behaviour = ("FORW", "BACK", "LEFT", "RIGHT")[i % 4]
        if i % 40 == 0:
            sim.reset(i)  # back to the middle, far from the walls
        before = sim.observe()
        after = sim.step(behaviour)
        # The user writes poses in degrees, to 0.1 cm and 0.1 degree.
        noise = rng.normal(0, [0.05, 0.05, 0.05, 0.05])
        rows.append((behaviour, round(before.x, 1), round(before.y, 1), round(math.degrees(before.heading), 1) % 360,
                     round(after.x + noise[0], 1), round(after.y + noise[1], 1), round(math.degrees(after.heading), 1) % 360))
    out = tmp_path / "gait.yaml"
    fits, block, lines = calibrate(_csv(tmp_path / "obs.csv", rows), out)
    assert [f.behaviour for f in fits] == ["FORW", "BACK", "LEFT", "RIGHT"]
    for f in fits:
        truth = TRUE.motions[f.behaviour]
        assert f.n == 200
        assert abs(f.step.mean - truth.step) < 4 * f.step.mean_se + 0.1
        assert abs(f.turn.mean - truth.turn) < 4 * f.turn.mean_se + 0.003
        assert abs(f.step.sd - truth.step_sd) < 4 * f.step.sd_se + 0.05
        assert abs(f.turn.sd - truth.turn_sd) < 4 * f.turn.sd_se + 0.003
    robot = RobotConfig.model_validate(yaml.safe_load(out.read_text())["robot"])
    assert robot.gait.FORW.step == pytest.approx(fits[0].step.mean, abs=1e-4)
    assert robot.gait.RIGHT.turn_sd == pytest.approx(fits[3].turn.sd, abs=1e-6)
    assert out.read_text() == block


def test_missing_behaviours_keep_their_defaults(tmp_path: Path) -> None:
    path = _csv(tmp_path / "obs.csv", [("FORW", 0, 0, 0, 12, 0, 0), ("forw", 0, 0, 0, 11, 0, 0)])
    fits, block, lines = calibrate(path)
    assert [f.behaviour for f in fits] == ["FORW"]
    assert fits[0].step.mean == pytest.approx(11.5) and fits[0].step.sd == pytest.approx(math.sqrt(0.5))
    assert lines[-1] == "no observations of BACK, LEFT, RIGHT: the config keeps their defaults"
    robot = RobotConfig.model_validate(yaml.safe_load(block)["robot"])
    assert robot.gait.BACK == RobotConfig().gait.BACK


def test_radians_flag(tmp_path: Path) -> None:
    rows = [("LEFT", 0, 0, 0, 0, 0, 0.25), ("LEFT", 0, 0, 0, 0, 0, 0.27)]
    fits, _, _ = calibrate(_csv(tmp_path / "obs.csv", rows), radians=True)
    assert fits[0].turn.mean == pytest.approx(0.26)
    fits, _, _ = calibrate(tmp_path / "obs.csv")
    assert fits[0].turn.mean == pytest.approx(math.radians(0.26))


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (HEADER + "\nFORW,0,0,90,1,abc,80\n", "obs.csv: row 2: y1: not a number: 'abc'"),
        (HEADER + "\n# note\nFORW,0,0,90,1,2,80\nJUMP,0,0,0,0,0,0\n", "obs.csv: row 4: behaviour: expected one of FORW, BACK, LEFT, RIGHT, got 'JUMP'"),
        (HEADER + "\nFORW,0,0,90,1,2\n", "obs.csv: row 2: expected 7 values, got 6"),
        (HEADER + "\nFORW,0,0,nan,1,2,3\n", "obs.csv: row 2: heading0: not a finite number: 'nan'"),
        ("behaviour,x,y\nFORW,0,0\n", "obs.csv: row 1: expected the header behaviour,x0,y0,heading0,x1,y1,heading1"),
        (HEADER + "\n", "obs.csv: no observations after the header"),
        (HEADER + "\nBACK,0,0,0,-9,0,0\n", "obs.csv: BACK: one observation cannot give a spread"),
        # Each pose is finite, but the step between them overflows.
        (HEADER + "\nFORW,-1e308,0,0,1e308,0,0\nFORW,0,0,0,1,0,0\n",
         "obs.csv: row 2: the cycle's step is not a finite number; are the poses in cm?"),
        # Poses in mm: a 120 cm step is one the simulator cannot walk without passing through walls.
        (HEADER + "\nFORW,0,0,0,1200,0,-7\nFORW,0,0,0,1000,0,-7\n",
         "obs.csv: the fitted gait is refused: gait.FORW: a cycle can move the robot up to"),
    ],
)
def test_bad_csv_is_one_line_naming_the_row(tmp_path: Path, body: str, message: str) -> None:
    path = tmp_path / "obs.csv"
    path.write_text(body)
    with pytest.raises(ConfigError) as caught:
        calibrate(path)
    assert str(caught.value).startswith(f"{tmp_path}/{message}")
    result = CliRunner().invoke(main, ["calibrate", str(path)])
    assert result.exit_code == 1
    assert result.output.strip().count("\n") == 0 and message in result.output


def test_cli_writes_the_block(tmp_path: Path) -> None:
    path = _csv(tmp_path / "obs.csv", [("RIGHT", 0, 0, 0, 0, 0, -15), ("RIGHT", 0, 0, 0, 0, 0, -14)])
    result = CliRunner().invoke(main, ["calibrate", str(path), "-o", str(tmp_path / "gait.yaml")])
    assert result.exit_code == 0, result.output
    assert f"wrote {tmp_path / 'gait.yaml'}" in result.output
    gait = yaml.safe_load((tmp_path / "gait.yaml").read_text())["robot"]["gait"]
    assert gait["RIGHT"]["turn"] == pytest.approx(math.radians(-14.5), abs=1e-6)


def test_radians_with_a_port_is_a_usage_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["calibrate", str(tmp_path / "obs.csv"), "--port", "sim", "--radians"])
    assert result.exit_code == 2
    assert result.output.strip() == "Error: --port records headings in degrees; drop --radians"
    assert not (tmp_path / "obs.csv").exists()  # refused before any cycle ran


def test_a_port_that_is_not_there_lists_the_ports_calibrate_takes(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["calibrate", str(tmp_path / "obs.csv"), "--port", "simulator"])
    assert result.exit_code == 1
    assert result.output == "Error: simulator: no such port; --port takes /dev/parportN or sim\n"
    assert not (tmp_path / "obs.csv").exists()


def test_a_byte_order_mark_before_the_header_is_read_past(tmp_path: Path) -> None:
    # Spreadsheets that export "CSV UTF-8" start the file with one.
    path = _csv(tmp_path / "obs.csv", [("LEFT", 0, 0, 0, 0, 0, 15), ("LEFT", 0, 0, 0, 0, 0, 17)])
    path.write_bytes("\ufeff".encode() + path.read_bytes())
    fits, _, _ = calibrate(path)
    assert fits[0].behaviour == "LEFT" and fits[0].turn.mean == pytest.approx(math.radians(16))


def test_cycles_of_several_robots_split_into_a_robots_spread_and_the_builds() -> None:
    """Robots whose mean turns differ by a known spread, each with its own cycle noise: the
    fit gives the cycle-to-cycle spread within a robot and the robots' spread apart, and the
    block it writes sets both; one robot's cycles have no build spread to give."""
    from dogbot.hardware.calibrate import Observation, fit, robot_block

    rng = np.random.default_rng(5)
    robots = rng.normal(-0.12, 0.04, 300)  # each robot's own mean turn
    observations = [Observation("FORW", (0.0, 0.0, 0.0), arc_end((0.0, 0.0, 0.0), 10.0 + rng.normal(0, 0.5), turn + rng.normal(0, 0.06)), r)
                    for r, turn in enumerate(robots) for _ in range(20)]
    (forw,) = fit(observations)
    assert forw.robots == 300 and forw.n == 6000
    assert forw.turn.sd == pytest.approx(0.06, rel=0.03) and forw.build_turn_sd == pytest.approx(np.std(robots), rel=0.08)
    assert forw.step.sd == pytest.approx(0.5, rel=0.03) and forw.build_step_sd < 0.05
    gait = RobotConfig.model_validate(yaml.safe_load(robot_block([forw], "obs.csv"))["robot"]).gait
    assert gait.FORW.build_turn_sd == pytest.approx(forw.build_turn_sd, abs=1e-6) and gait.FORW.turn_sd == pytest.approx(0.06, rel=0.03)
    (one,) = fit([o for o in observations if o.robot == 0])
    assert one.robots == 1 and one.build_turn_sd == 0.0 and "build" not in robot_block([one], "obs.csv")
