"""How the simulated robot meets a wall (model 4): the hull rubs on it, and each behaviour
drives the body with its own limits. The twin's figures these stand for are in
docs/twin.md, "At a wall" (benchmarks/bench_wall_push.py)."""

import dataclasses
import math
from pathlib import Path

import pytest

from dogbot import robot
from dogbot.config import ExperimentConfig, load_config
from dogbot.errors import ConfigError
from dogbot.sim import simulator
from dogbot.sim.gait import DRIVE_TORQUE, SHIPPED_GAIT, TURN_TORQUE, GaitModel
from dogbot.sim.randomize import episode_gait
from dogbot.sim.simulator import MazeSim

from .conftest import box_maze

# The shipped means without their noise: every cycle is the mean robot's.
MEAN_GAIT = GaitModel({name: dataclasses.replace(m, step_sd=0.0, turn_sd=0.0) for name, m in SHIPPED_GAIT.motions.items()})
WALL_Y = 300.0
MAZE1 = Path(__file__).resolve().parents[2] / "mazes" / "maze1.yaml"


def turn_a_cycle(gait: GaitModel, action: str, heading: float, x: float, y: float, walls, cycles: int) -> float:
    sim = MazeSim(box_maze(heading=heading, x=x, y=y, walls=walls), gait)
    first = sim.reset(0)
    last = first
    for _ in range(cycles):
        last = sim.step(action)
    return (last.heading - first.heading) / cycles


def nose_at_wall(gait: GaitModel, degrees_off_normal: float) -> float:
    """FORW into the wall y = WALL_Y, heading this far right of its normal: the mean turn a cycle."""
    heading = math.pi / 2 - math.radians(degrees_off_normal)
    top = max(robot.HALF_L * math.sin(heading) + side * robot.HALF_W * math.cos(heading) for side in (1, -1))
    return turn_a_cycle(gait, "FORW", heading, 200.0, WALL_Y - 2 - top, [(0, WALL_Y, 400, WALL_Y)], 4)


def test_met_at_an_angle_the_robot_squares_up_to_the_wall_and_friction_is_why(monkeypatch):
    # The twin turns +0.09 rad a cycle towards the wall's normal at 20 deg (its frame rubs on the wall).
    assert nose_at_wall(MEAN_GAIT, 20) > 0.05
    monkeypatch.setattr(simulator, "WALL_FRICTION", 0.0)  # frictionless walls, as model 3 had
    assert nose_at_wall(MEAN_GAIT, 20) < -0.05  # it slides along and drifts on to the right


def beside_a_wall_turning(gait: GaitModel, action: str) -> float:
    """Heading up with a wall 1 cm off its left side: the mean turn a cycle of LEFT or RIGHT."""
    x = 200.0 + 1 + robot.HALF_W + 1
    return turn_a_cycle(gait, action, math.pi / 2, x, 200.0, [(200, 0, 200, 400)], 3)


@pytest.mark.parametrize("action, sign", [("LEFT", 1), ("RIGHT", -1)])
def test_beside_a_wall_a_turn_in_place_is_not_jammed(action, sign):
    # The twin turns 0.50 / 0.46 rad a cycle here, 0.59 in the open.
    assert sign * beside_a_wall_turning(MEAN_GAIT, action) > 0.4
    # At the walking behaviours' torque limit the rubbing corner holds it.
    weak = GaitModel({**MEAN_GAIT.motions, action: dataclasses.replace(MEAN_GAIT.motions[action], max_torque=DRIVE_TORQUE)})
    assert sign * beside_a_wall_turning(weak, action) < 0.15


def test_the_drive_limits_are_config_values_and_too_weak_a_drive_is_one_line(tmp_path):
    # A behaviour given in part keeps the rest of its own defaults: LEFT's turn torque, not the walkers'.
    config = ExperimentConfig.model_validate({"maze": str(MAZE1), "robot": {"gait": {
        "LEFT": {"max_torque": 3e4}, "RIGHT": {"turn": -0.5}, "FORW": {"max_force": 900}}}})
    motions = config.robot.gait_model().motions
    assert (motions["LEFT"].max_torque, motions["LEFT"].max_force) == (3e4, SHIPPED_GAIT.motions["LEFT"].max_force)
    assert motions["RIGHT"].max_torque == TURN_TORQUE != DRIVE_TORQUE
    assert (motions["FORW"].max_force, motions["FORW"].max_torque) == (900, DRIVE_TORQUE)
    path = tmp_path / "weak.yaml"
    path.write_text(f"maze: {MAZE1}\nrobot: {{gait: {{FORW: {{max_force: 100}}}}}}\n")
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert str(caught.value) == (f"{path}: robot: gait.FORW.max_force: 100 cannot bring the robot to the cycle's "
                                 "speed within a substep; at least 274 (fewer substeps need less)")


def test_an_episodes_drawn_robot_keeps_its_behaviours_drive_limits():
    # Limits of their own for every behaviour, so that a default put back in their place shows.
    built = GaitModel({name: dataclasses.replace(m, build_step_sd=0.4, build_turn_sd=0.03, max_force=3000.0 + i,
                                                 max_torque=60000.0 + i)
                       for i, (name, m) in enumerate(SHIPPED_GAIT.motions.items())})
    drawn = episode_gait(built, 0.1, 0.1, seed=5)
    for i, (name, motion) in enumerate(drawn.motions.items()):
        assert (motion.max_force, motion.max_torque) == (3000.0 + i, 60000.0 + i)
        mean = built.motions[name]
        assert motion.turn != mean.turn and motion.step != mean.step
        assert (motion.step_sd, motion.turn_sd) == (mean.step_sd, mean.turn_sd)
        assert (motion.build_step_sd, motion.build_turn_sd) == (0.0, 0.0)  # the robot is drawn: no spread left
