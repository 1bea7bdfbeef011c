"""MazeSim: the robot in a maze, as a pymunk rigid body among static wall segments.

Observation
    ``Observation(sensors, x, y, heading)``: the six touch sensors SL, SR, TS1,
    TS2, TS3, TS4 (True while the sensor overlaps a wall) and the body pose in
    cm and radians (see ``dogbot.robot`` for the layout).

Action
    One of FORW, BACK, LEFT, RIGHT: one gait cycle, whose step length and
    rotation are drawn from the gait model; or STOP (hold still one cycle).
    The cycle is driven through the physics over ``substeps`` steps, as in
    pymunk's top-down ``tank.py``: a kinematic control body moves along the
    drawn arc and drags the robot through a pivot and a gear joint of limited
    force (each behaviour's own: ``Motion.max_force``, ``max_torque``), so in
    free space the robot follows the arc while wall contacts (unlimited, with
    the twin's friction, WALL_FRICTION) stop or deflect it: meeting a wall
    nearly head-on it squares up to it, pushed into one obliquely it slides
    along it, and it never passes through.

Free space
    Where no wall is within reach of the whole cycle (the robot's shapes swept
    by the cycle's step and turn, checked on a ``ClearanceGrid``), the drive
    has nothing to push against and the physics reduces to a closed form: the
    robot moves along the same arc the space steps would take it
    (``dogbot.sim.freemotion.glide``), without stepping the space. Only
    cycles near a wall run the contact solver. ``reference=True`` steps the
    space in every cycle and builds a new space per episode, as model 2 did;
    the tests hold the two to the same trajectories.

Episode end
    The simulator never ends an episode itself; the episode runner
    (``dogbot.episode.runner``) applies the paper's stop conditions, using
    ``goal_reached()``, ``distance_to_goal()`` and ``obstacle_to_goal()``.

Randomness
    Only from the ``numpy.random.Generator`` made by ``reset(seed)``; every
    reset puts a new robot (bodies and joints) into the space, so a seed and an
    action sequence give a bit-identical trajectory whatever ran before.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pymunk

from dogbot import robot
from dogbot.maze.model import Maze
from dogbot.maze.referee import DistanceFn, MazeReferee
from dogbot.robot import Observation
from dogbot.sim.clearance import clearance_grid
from dogbot.sim.drivecalls import ZERO, clear_bias, drive_calls, set_angle, set_position, set_spin, set_velocity
from dogbot.sim.freemotion import glide
from dogbot.sim.gait import DRIVE_FORCE, DRIVE_TORQUE, SHIPPED_GAIT, GaitModel
from dogbot.vocabulary import IDLE, SENSORS

MODEL_VERSION = 4
"""Bumped whenever a change to the physics changes trajectories: a program
record stores it, so a replay that no longer matches can say why.
Model 3: free-space cycles in closed form (same arcs as model 2 to rounding;
near walls the same solver, started from a pose that differs by rounding).
Model 4: the hull rubs on walls (WALL_FRICTION) and each behaviour has its own
drive limits (Motion.max_force, max_torque); free-space cycles are model 3's."""

WALL_TYPE = 1
HULL_TYPE = 2
SENSOR_TYPE_BASE = 10  # sensor i has collision type SENSOR_TYPE_BASE + i

_WALL_CATEGORY = 0b001
_ROBOT_CATEGORY = 0b010
_WALLS_ONLY = pymunk.ShapeFilter(mask=_WALL_CATEGORY)

# Space steps with the drive stopped at the end of every cycle: the first
# carries out the last substep's move (see step); the others let the contact
# solver push out any overlap the drive left, before the sensors are read.
SETTLE_STEPS = 2

# Fraction of a contact overlap left uncorrected after one second. pymunk's
# default suits 1/60 s steps; ours are 0.1 s, and a cycle must end with the
# robot out of the wall, so correct about 90 % of an overlap per space step.
COLLISION_BIAS = 1e-10

WALL_FRICTION = 0.5
"""The bumper frame on a wall: the twin's contact (its frame's 0.5 against the wall's 0.3;
MuJoCo takes the larger). The friction is what squares a robot up to a wall it meets
at an angle: rubbing along the wall, the front corner is held back."""

NOISE_BLOCK = 128  # unit-noise values drawn at a time (two per cycle)

_CLEAR = (False,) * len(SENSORS)
_STANDING = (DRIVE_FORCE, DRIVE_TORQUE)  # the drive's limits of a new robot and of STOP
_set_shape_body = pymunk.Shape.body.fset
_set_max_bias = pymunk.Constraint.max_bias.fset
_set_max_force = pymunk.Constraint.max_force.fset


class MazeSim(MazeReferee):
    """The simulated body of the episode runner, and its own referee."""

    def __init__(
        self,
        maze: Maze,
        gait: GaitModel = SHIPPED_GAIT,
        *,
        substeps: int = 8,
        cycle_seconds: float = 0.8,
        distance: DistanceFn | None = None,
        reference: bool = False,
    ) -> None:
        super().__init__(maze, distance)
        self.reference = reference
        self._free = clearance_grid(maze).cycle_is_free
        self.gait = gait
        self.substeps = substeps
        self.dt = cycle_seconds / substeps
        self.settle_steps = SETTLE_STEPS
        self.rng = np.random.default_rng()
        self._noise: list[float] = []
        self._noise_next = 0
        self.space: pymunk.Space
        self.body: pymunk.Body
        self._touching = [0] * len(SENSORS)
        self._build_space()
        self._add_robot()

    # -- construction ----------------------------------------------------
    # The walls and the contact handlers are built once; every reset replaces the
    # robot (bodies, shapes, joints) by fresh objects, so no state of the previous
    # episode survives: not the joints' accumulated impulses, not the body's
    # contact-correction velocity. A test holds a long-used simulator to the
    # trajectories of fresh ones.
    def _build_space(self) -> None:
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.collision_bias = COLLISION_BIAS
        radius = self.maze.wall_thickness / 2
        for x1, y1, x2, y2 in self.maze.all_walls():
            wall = pymunk.Segment(space.static_body, (x1, y1), (x2, y2), radius)
            wall.friction = WALL_FRICTION  # the hull's is 1: pymunk multiplies the two
            # Elasticity stays at pymunk's default, 0: nothing bounces.
            wall.collision_type = WALL_TYPE
            wall.filter = pymunk.ShapeFilter(categories=_WALL_CATEGORY)
            space.add(wall)
        for index in range(len(SENSORS)):
            space.on_collision(
                SENSOR_TYPE_BASE + index, WALL_TYPE, begin=self._on_touch, separate=self._on_release, data=index
            )
        self.space = space
        self._robot: tuple[Any, ...] = ()
        self._shapes: tuple[pymunk.Shape, ...] = ()

    def _add_robot(self) -> None:
        """The robot at rest at the start pose, with new joints, in place of the previous episode's."""
        space = self.space
        if self._robot:
            space.remove(*self._robot)  # fires `separate` for its contacts; the counts restart below
        # (Property setters called directly: pymunk routes attribute assignment
        # through a Python hook, and a new robot per episode makes many.)
        # Out of the space, a body keeps its pose, its velocities and the contact
        # solver's last position correction (a bias velocity due at its next
        # step); the first two are set here and the third is cleared, so the
        # bodies are made once (a kinematic body never gets a correction). The
        # shapes' contacts went with the removal. The joints are new every
        # episode: Chipmunk keeps a joint's accumulated impulse to warm-start the
        # next solve, and has no call that clears it.
        if self._robot and clear_bias(self.body):
            body, control = self.body, self.control
        else:
            body = pymunk.Body(robot.MASS, robot.MOMENT)
            control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            for shape in self._shapes or self._make_shapes():
                _set_shape_body(shape, body)
        hull, *sensors = self._shapes
        start = self.maze.start
        for moved, heading in ((body, start.heading), (control, 0.0)):
            set_position(moved, (start.x, start.y))
            set_angle(moved, heading)
            set_velocity(moved, ZERO)
            set_spin(moved, 0.0)
        # The control body carries the gait; the joints only match velocities
        # (max_bias 0), so the robot never snaps back to where the gait "wanted" it.
        pivot = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        for joint, force in zip((pivot, gear), _STANDING):
            _set_max_bias(joint, 0.0)
            _set_max_force(joint, force)
        self._joints = (pivot, gear)
        self._limits = _STANDING
        # One add: pymunk adds the bodies first, then the shapes and joints in this order.
        space.add(body, hull, control, pivot, gear, *sensors)
        self.control = control
        self._robot = (body, hull, control, pivot, gear, *sensors)
        self.body = body
        self._touching = [0] * len(SENSORS)
        self._drive_calls = drive_calls(space, body, control, public=self.reference)

    def _make_shapes(self) -> tuple[pymunk.Shape, ...]:
        """The hull and the six sensors, not yet on a body."""
        robot_filter = pymunk.ShapeFilter(group=1, categories=_ROBOT_CATEGORY, mask=_WALL_CATEGORY)
        hull = pymunk.Poly(None, robot.HULL)
        hull.collision_type = HULL_TYPE
        hull.friction = 1.0
        hull.filter = robot_filter
        sensors = []
        for index, name in enumerate(SENSORS):
            x1, y1, x2, y2, r = robot.SENSOR_SEGMENTS[name]
            sensor = pymunk.Segment(None, (x1, y1), (x2, y2), r)
            sensor.sensor = True
            sensor.collision_type = SENSOR_TYPE_BASE + index
            sensor.filter = robot_filter
            sensors.append(sensor)
        self._shapes = (hull, *sensors)
        return self._shapes

    # Contact bookkeeping: a sensor may touch two walls at once (a corner), so count.
    # pymunk also calls `separate` when a space is deallocated, which the garbage
    # collector does at a moment nobody chooses (a discarded simulator's space):
    # only this simulator's space may change the counts.
    def _on_touch(self, arbiter: pymunk.Arbiter, space: pymunk.Space, index: int) -> None:
        if space is self.space:
            self._touching[index] += 1

    def _on_release(self, arbiter: pymunk.Arbiter, space: pymunk.Space, index: int) -> None:
        if space is self.space:
            self._touching[index] -= 1

    # -- the body API ----------------------------------------------------
    def reset(self, seed: int | None = None) -> Observation:
        self.rng = np.random.default_rng(seed)
        self._noise: list[float] = []
        self._noise_next = 0
        if self.reference:
            self._build_space()  # as model 2 did: a whole new space per episode
        self._add_robot()
        # One zero-length step lets pymunk report contacts present at the start pose.
        self.space.step(self.dt)
        return self.observe()

    def step(self, action: str) -> Observation:
        if action == IDLE:
            length, turn, limits = 0.0, 0.0, _STANDING
        else:
            # GaitModel.motion, inlined: this runs once per step of every episode.
            z_step, z_turn = self._draw_noise()
            m = self.gait.motions[action]
            length, turn, limits = m.step + m.step_sd * z_step, m.turn + m.turn_sd * z_turn, (m.max_force, m.max_torque)
        if not self.reference:
            calls = self._drive_calls
            position = calls.get_position(calls.body)
            x, y, heading = position.x, position.y, calls.get_angle(calls.body)
            if self._free(x, y, heading, length, turn):  # contact_free, without the extra call
                # No contact can begin, and none is on (the sensors read clear:
                # the last space step saw this pose).
                if length or turn:
                    return self._glide(x, y, heading, length, turn)
                return self.observe()
        if limits != self._limits:
            # Each behaviour pushes as hard as its legs can (Motion.max_force, max_torque).
            self._limits = limits
            for joint, force in zip(self._joints, limits):
                _set_max_force(joint, force)
        self._drive(length, turn)
        return self.observe()

    def contact_free(self, x: float, y: float, heading: float, length: float, turn: float) -> bool:
        """Can no wall come within reach of the robot in a cycle of ``length`` and
        ``turn`` from this pose? (See ClearanceGrid.cycle_is_free.)"""
        return self._free(x, y, heading, length, turn)

    def _drive(self, length: float, turn: float) -> None:
        """One gait cycle through the contact solver."""
        duration = self.dt * self.substeps
        speed = length / duration
        spin = turn / duration
        # pymunk moves bodies before it solves constraints, so a body at rest
        # only starts moving one space step after the drive does: drive for
        # `substeps` solves, then let one last step carry out the final move.
        # The spin is constant over the cycle; only the direction of travel
        # follows the body's actual heading, which contacts may have changed.
        # (Locals for every call: this loop is most of a contact cycle's cost.)
        calls = self._drive_calls
        step_space, space, body, control = calls.step, calls.space, calls.body, calls.control
        get_angle, set_velocity, set_spin = calls.get_angle, calls.set_velocity, calls.set_spin
        dt, cos, sin = self.dt, math.cos, math.sin
        set_spin(control, spin)
        for _ in range(self.substeps):
            angle = get_angle(body)
            set_velocity(control, (speed * cos(angle), speed * sin(angle)))
            step_space(space, dt)
        set_velocity(control, ZERO)
        set_spin(control, 0.0)
        for _ in range(self.settle_steps):
            step_space(space, dt)
        # A gait cycle ends with the legs planted: no momentum carries over.
        set_velocity(body, ZERO)
        set_spin(body, 0.0)

    def _glide(self, x: float, y: float, heading: float, length: float, turn: float) -> Observation:
        """The cycle of ``_drive`` with no contact, in closed form (see ``glide``)."""
        x, y, heading = glide(x, y, heading, length, turn, self.substeps)
        set_position(self.body, (x, y))
        set_angle(self.body, heading)
        self._xy = (x, y)
        return Observation(_CLEAR, x, y, heading)

    def _draw_noise(self) -> tuple[float, float]:
        """Two unit-noise values for one cycle, drawn ahead in blocks (one numpy
        call per 64 cycles instead of one per cycle: the same numbers either way)."""
        i = self._noise_next
        if i + 2 > len(self._noise):
            self._noise = self.gait.unit_noise(self.rng, NOISE_BLOCK).tolist()
            i = 0
        self._noise_next = i + 2
        return self._noise[i], self._noise[i + 1]

    def halt(self) -> None:
        """Nothing to stop in a simulation; present for the runner's fail-safe seam."""

    def observe(self) -> Observation:
        calls = self._drive_calls
        position = calls.get_position(calls.body)
        x, y = position.x, position.y
        self._xy = (x, y)  # the goal queries of this step reuse it
        touching = self._touching
        sensors = (
            touching[0] > 0,
            touching[1] > 0,
            touching[2] > 0,
            touching[3] > 0,
            touching[4] > 0,
            touching[5] > 0,
        )
        return Observation(sensors, x, y, calls.get_angle(calls.body))

    # distance_to_goal and goal_reached are MazeReferee's, at the pose ``observe`` or ``_glide`` left in ``_xy``.
    def obstacle_to_goal(self) -> bool:
        """The paper's hasObstacle: does the straight line from the robot to the goal cross a wall?"""
        goal = self.maze.goal
        hit = self.space.segment_query_first(self.body.position, (goal.x, goal.y), 0.0, _WALLS_ONLY)
        return hit is not None
