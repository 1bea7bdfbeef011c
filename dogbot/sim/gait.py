"""The gait model: the paper's "mapping function" from a behaviour to the motion of one cycle.

The paper measured the real robot's walking speed and inclined angle and put
them, with random variation, into its simulator ('FORW': 12 cm per step and
-0.12306 rad, i.e. the robot drifts right); dogbot's come from the MuJoCo twin. Each behaviour here has a mean
step length (cm along the heading, negative backwards), a mean rotation (rad,
counter-clockwise positive) and a spread for each. A cycle's actual motion is
drawn around the means from the simulator's seeded generator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dogbot import robot
from dogbot.vocabulary import ACTIONS

NOISE_REACH = {"normal": 6.0, "uniform": math.sqrt(3.0)}
"""How far a unit noise value of each distribution reaches, in standard deviations:
all of a uniform draw; a normal draw goes beyond 6 about once in 500 million."""

MAX_SUBSTEP_TRAVEL = 10.0
"""The farthest (cm) any point of the robot may move in one physics step (the
config refuses a gait that could go farther). pymunk resolves a contact by
pushing the bodies apart the short way, so a hull that gets deep enough into a
wall in one step comes out on its far side. With 2 cm walls, driving or spinning
into one at 15 cm a step leaves the robot on its side and 20 cm takes it
through (tests/sim/test_simulator.py, with the limit set to each); 10 keeps a margin."""


DRIVE_FORCE = 2.0e3
DRIVE_TORQUE = 2.0e4
"""The drive's limits where a behaviour states none (and while the robot stands,
STOP): strong enough to accelerate the 1.5 kg body to gait speed within one
substep, and finite, so that wall contacts (unlimited) always win."""


@dataclass(frozen=True)
class Motion:
    """Mean motion of one gait cycle and its standard deviations: ``step_sd`` and
    ``turn_sd`` from cycle to cycle of one robot, ``build_step_sd`` and ``build_turn_sd``
    of the means from robot to robot (each episode is one robot, drawn from its seed:
    ``dogbot.sim.randomize.episode_gait``); and how hard the legs can drive the body
    against an obstacle: ``max_force`` (kg cm/s^2) and ``max_torque`` (kg cm^2/s^2),
    the limits of the simulator's drive joints while this behaviour runs."""

    step: float
    turn: float
    step_sd: float = 0.0
    turn_sd: float = 0.0
    build_step_sd: float = 0.0
    build_turn_sd: float = 0.0
    max_force: float = DRIVE_FORCE
    max_torque: float = DRIVE_TORQUE


@dataclass(frozen=True)
class GaitModel:
    motions: dict[str, Motion]
    distribution: str = "normal"  # or "uniform": same mean and standard deviation, bounded

    def unit_noise(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws of zero mean and unit variance. Drawing n at once gives the
        same numbers as n single draws, so callers may draw ahead in blocks."""
        if self.distribution == "normal":
            return rng.standard_normal(n)
        # A uniform variable on [-sqrt(3), sqrt(3)] has unit variance.
        bound = NOISE_REACH["uniform"]
        return rng.uniform(-bound, bound, n)

    def motion(self, action: str, z_step: float, z_turn: float) -> tuple[float, float]:
        """The cycle's (step, turn) for unit noise values ``z_step`` and ``z_turn``."""
        m = self.motions[action]
        return m.step + m.step_sd * z_step, m.turn + m.turn_sd * z_turn


def fastest_cycle(motion: Motion, distribution: str, step_scale: float = 1.0,
                  turn_scale: float = 1.0) -> tuple[float, float]:
    """The largest step (cm) and turn (rad) a cycle of ``motion`` can take: each mean
    (scaled by the per-episode envelope, at most ``1 + randomize``) plus its build's and
    its noise's reach."""
    reach = NOISE_REACH[distribution]
    step = abs(motion.step) * step_scale + reach * (motion.build_step_sd + motion.step_sd)
    turn = abs(motion.turn) * turn_scale + reach * (motion.build_turn_sd + motion.turn_sd)
    return step, turn


def least_drive(motion: Motion, distribution: str, cycle_seconds: float, substeps: int,
                step_scale: float = 1.0, turn_scale: float = 1.0) -> tuple[float, float]:
    """The smallest force and torque that bring the robot at rest to the fastest
    cycle's speed and spin within one substep. Below them the drive lags the gait in
    free space, where the simulator moves the robot along the gait's arc in closed
    form (``dogbot.sim.freemotion``) as if it did not; so the config refuses them."""
    step, turn = fastest_cycle(motion, distribution, step_scale, turn_scale)
    per_second = substeps / cycle_seconds**2  # (cycle's travel / cycle_seconds) / substep's seconds
    return robot.MASS * step * per_second, robot.MOMENT * turn * per_second


def cycle_travel(motion: Motion, distribution: str, step_scale: float = 1.0, turn_scale: float = 1.0) -> float:
    """The farthest any point of the robot can move in one cycle of ``motion`` (cm):
    the step plus the turn's arc at the robot's reach, for the fastest cycle (``fastest_cycle``)."""
    step, turn = fastest_cycle(motion, distribution, step_scale, turn_scale)
    return step + robot.REACH * turn


TURN_TORQUE = 5.0e4
"""LEFT's and RIGHT's torque limit: turning in place, all four legs push round the
body, and the twin turns almost freely beside a wall it rubs on (0.50 rad a cycle
against 0.59 in the open); at DRIVE_TORQUE the simulator's robot jams there (0.04;
0.05 on model 3's frictionless walls, where the corner's push off the wall jammed it).
Fitted to the twin at walls (benchmarks/bench_wall_push.py; docs/twin.md, "At a wall")."""

SHIPPED_GAIT = GaitModel(
    {
        "FORW": Motion(step=9.96, turn=-0.12324, step_sd=0.78, turn_sd=0.0668),
        "BACK": Motion(step=-10.08, turn=0.1283, step_sd=0.71, turn_sd=0.0677),
        "LEFT": Motion(step=-1.87, turn=0.5944, step_sd=1.03, turn_sd=0.0785, max_torque=TURN_TORQUE),
        "RIGHT": Motion(step=1.92, turn=-0.5864, step_sd=1.49, turn_sd=0.0690, max_torque=TURN_TORQUE),
    }
)
"""Defaults: the MuJoCo twin's gait (docs/twin.md), the twin with its legs under the
chassis and trimmed to the paper's FORW drift (``dogbot.twin.settings.PAPER_FIT``,
-0.12306 rad a cycle), 1000 cycles per behaviour on 20 robots (noise seeds: servo
offsets, foot friction)::

    dogbot twin gaits configs/maze1.yaml --cycles 50 --seeds 20

FORW's stride is the twin's 9.96 cm, not the paper's 12: the simulator walks what
the physical model walks (docs/twin.md, "The bars round the feet"), and no setting
of the twin's servos that keeps it upright reaches 12 cm. The episodes keep the
paper's 100 steps, so a robot walks 10 m where the paper's walked 12. Before f89de91 FORW's means were the paper's 12 cm (and, until 3915273, the
other behaviours those of a sprawled twin); a run folder keeps its own gait in
config.yaml.

The spreads are the twin's too: the paper says its simulator adds random
variation but gives no figure. They are over all 20 robots' cycles, so they hold the
robot-to-robot differences as well as the cycle-to-cycle ones, and every cycle draws
afresh: the build spreads are 0. ``dogbot twin gaits -o`` writes the two apart
(FORW: a robot's turn varies by 0.056 rad from cycle to cycle, and the robots' mean
turns by 0.037 rad, 30 % of the drift), and a config that sets them makes every episode
one robot drawn from them (``dogbot.sim.randomize``), as every twin episode is a robot
of its own; docs/twin.md, "Robots that differ", says what that does to the mazes.
``dogbot calibrate`` replaces all of it with a real robot's measurements, and a real
robot is one robot: its build spreads are 0."""

assert tuple(SHIPPED_GAIT.motions) == ACTIONS
