"""MazeTwin: the robot in a maze, as the MuJoCo twin: a body of the episode runner and its own referee.

Model
    One MuJoCo model per maze, built once (``build_model``): the maze's wall
    segments (bounds included) stand ``WALL_HEIGHT`` tall, as thick as the
    maze says, and the six sensors (``robot.SENSOR_SEGMENTS``) ride on the
    trunk as capsules that touch nothing, on a massless bumper frame the size
    of the robot's footprint that meets the walls before any foot does. ``reset(seed)`` reuses the model and
    its ``MjData`` (the walker resets the data), so episodes cost no rebuild.

Observation
    ``Observation(sensors, x, y, heading)`` after every gait cycle, as
    ``MazeSim`` gives it: a sensor reads touched when its shape overlaps a wall
    (signed distance <= 0) in the pose the cycle ended in, with the legs back
    on the floor; contacts during the cycle that are gone at its end do not
    count, as in the simulator, whose contact counts are read after the
    cycle's settle steps. The heading accumulates (it is not wrapped), the way
    an ``Observation`` says.

Action
    FORW, BACK, LEFT, RIGHT: one gait cycle of ``PHASE_TABLE`` played through
    the leg boards, with the host's all-STOP before a change of behaviour; IDLE
    (STOP): an all-STOP cycle. ``halt()`` strobes an all-STOP phase, as the
    hardware body does, so every leg ends at STOP.

Referee
    ``MazeReferee`` at the trunk's position, as ``MazeSim`` is: the same
    distance, goal and wall-between terms (``dogbot.maze.referee``).

Randomness
    Only the walker's, from ``reset(seed)``: servo offsets and foot friction.
    The physics is deterministic, so a seed and an action sequence give the
    same trajectory whatever ran before, in any process.
"""

from __future__ import annotations

import math

from dogbot import robot
from dogbot.maze.model import Maze
from dogbot.maze.referee import DistanceFn, MazeReferee
from dogbot.robot import Observation
from dogbot.twin.engine import mujoco
from dogbot.twin.model import TwinModel, build_model
from dogbot.twin.settings import TwinSettings
from dogbot.twin.walker import ALL_STOP, Walker
from dogbot.vocabulary import SENSORS, SensorTuple

TOUCH_DISTMAX = 0.01
"""m: how far mj_geomDistance looks; any positive answer means "not touched"."""


def maze_model(maze: Maze, settings: TwinSettings) -> TwinModel:
    """The twin among the maze's walls, with the six sensors on its trunk, round the feet on the
    bumper frame of the robot's footprint (``robot.LENGTH`` x ``robot.WIDTH``)."""
    return build_model(settings, walls=maze.all_walls(), wall_thickness=maze.wall_thickness,
                       sensors=robot.SENSOR_SEGMENTS, bumper=(robot.HALF_L, robot.HALF_W))


class MazeTwin(MazeReferee):
    """The twin body of the episode runner, and its own referee."""

    def __init__(self, maze: Maze, settings: TwinSettings, *, distance: DistanceFn | None = None) -> None:
        super().__init__(maze, distance)
        self.mj = mujoco()
        self.twin = maze_model(maze, settings)
        self.walker = Walker(self.twin)
        self._sensor_geoms = tuple(self.twin.sensors[name] for name in SENSORS)
        self._heading = maze.start.heading
        self._raw_heading = maze.start.heading

    @property
    def fell(self) -> bool:
        """Has the robot fallen over in this episode (tilt > 45 degrees, or the trunk on the floor)?"""
        return self.walker.fell

    # -- the body API ----------------------------------------------------
    def reset(self, seed: int | None = None) -> Observation:
        start = self.maze.start
        self.walker.reset(seed, x=start.x, y=start.y, heading=start.heading)  # type: ignore[arg-type]
        self._heading = self._raw_heading = start.heading
        return self.observe()

    def step(self, action: str) -> Observation:
        self.walker.cycle(action)
        return self.observe()

    def halt(self) -> None:
        """All legs STOP: one all-STOP phase, as the hardware body strobes on every way out."""
        self.walker.phase(ALL_STOP)

    def observe(self) -> Observation:
        x, y, raw = self.walker.pose()
        # The walker's heading is wrapped to (-pi, pi]; a cycle turns far less than pi.
        turn = math.remainder(raw - self._raw_heading, math.tau)
        self._raw_heading = raw
        self._heading += turn
        self.place(x, y)
        return Observation(self.touched(), x, y, self._heading)

    def touched(self) -> SensorTuple:
        """Each sensor: does its capsule overlap a wall in the current pose?"""
        mj, model, data = self.mj, self.walker.model, self.walker.data
        mj.mj_kinematics(model, data)  # geom poses of this qpos (mj_step leaves those of the step's start)
        walls = self.twin.walls
        return tuple(  # type: ignore[return-value]
            any(mj.mj_geomDistance(model, data, sensor, wall, TOUCH_DISTMAX, None) <= 0.0 for wall in walls)
            for sensor in self._sensor_geoms
        )
