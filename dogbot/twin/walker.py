"""The twin on its floor: leg boards, servos and physics, stepped as the host steps the robot.

``Walker(model)`` owns one ``MjData``. ``reset(seed)`` stands the robot at the
origin heading +x with this episode's noise (each joint's calibration
offset, each foot's friction) drawn from ``np.random.default_rng(seed)``, and
lets it settle. ``cycle(behaviour)`` plays one gait cycle exactly as the host
arbitrator does: if the behaviour differs from the previous cycle's, first
one all-STOP phase (the resynchronisation of the phase bits), then each phase
of ``PHASE_TABLE[behaviour]``: the word is taken up at the next 20 ms frame,
the boards run until BUSY falls, and the host, polling BUSY, strobes the next
word during the following frame, so each phase lasts its longest stroke plus
one frame. ``pose()`` reads the trunk: x, y (cm), heading (rad), and
``tilt()`` its roll and pitch.

Every frame is reported to ``on_frame`` (if given) with what the boards sent
and which feet touched the floor: the gait measurements count dragging
feet from it, the pictures draw from it. Without a callback neither the
strokes nor the feet's contacts are read: only the fall check looks at contacts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dogbot.legtables import LEGS, PHASE_TABLE, STOP, needs_resync
from dogbot.twin.engine import mujoco
from dogbot.twin.legboard import LegBoards, Tables
from dogbot.twin.model import TwinModel
from dogbot.twin.servo import Servos
from dogbot.vocabulary import IDLE

STEPS_PER_FRAME_S = 0.020  # legtables.FRAME_S, the boards' frame
SETTLE_FRAMES = 15
FALL_TILT_DEG = 45.0
ALL_STOP = (STOP,) * len(LEGS)


@dataclass(frozen=True)
class FrameRecord:
    """One 20 ms frame: the strokes running (None: idle), the pulses sent, the commanded
    joint angles (rad), the feet on the floor at the frame's end."""

    time: float
    strokes: tuple[int | None, ...]
    pulses: np.ndarray
    commanded: np.ndarray
    touching: np.ndarray


def _ctrl_view(ctrl: np.ndarray, actuators: np.ndarray) -> np.ndarray:
    """The leg actuators' controls as a writable (4, 3) view of ``MjData.ctrl``: a frame's
    ten writes then copy in place instead of scattering through an index array."""
    first = int(actuators.flat[0])
    if not np.array_equal(actuators.ravel(), np.arange(first, first + actuators.size)):
        raise ValueError("the twin's leg actuators must be numbered in LEGS x joints order")
    return ctrl[first:first + actuators.size].reshape(actuators.shape)


class Walker:
    def __init__(self, model: TwinModel, tables: Tables | None = None,
                 on_frame: Callable[[FrameRecord], None] | None = None) -> None:
        self.mj = mujoco()
        self.twin = model
        self.model = model.model
        self.data = self.mj.MjData(self.model)
        self.boards = LegBoards(tables)
        self.on_frame = on_frame
        self.settings = model.settings
        self.steps_per_frame = max(1, round(STEPS_PER_FRAME_S / self.model.opt.timestep))
        self._base_friction = self.model.geom_friction[model.feet].copy()
        self._foot_index = {int(g): i for i, g in enumerate(model.feet)}
        self._world = {model.floor, *model.walls}
        self._trunk_geoms = {g for g in range(self.model.ngeom) if self.model.geom_bodyid[g] == model.trunk}
        self._ctrl = _ctrl_view(self.data.ctrl, model.actuators)
        self.previous: str | None = None
        self.time = 0.0
        self.fell = False
        self.reset(0)

    # -- episode -----------------------------------------------------------
    def reset(self, seed: int, x: float = 0.0, y: float = 0.0, heading: float = 0.0) -> None:
        """A fresh robot at (x, y) cm facing ``heading``, with this seed's noise, settled on its feet."""
        rng = np.random.default_rng(seed)
        noise = self.settings.noise
        offsets = rng.normal(0.0, math.radians(noise.servo_offset_deg), (len(LEGS), 3))
        friction = self.settings.friction * np.clip(1.0 + noise.friction_sd * rng.standard_normal(len(LEGS)), 0.2, None)
        self.model.geom_friction[self.twin.feet] = self._base_friction
        self.model.geom_friction[self.twin.feet, 0] = friction
        mj = self.mj
        mj.mj_resetData(self.model, self.data)
        self.boards.reset()
        self.servos = Servos(self.settings, offsets)
        start = self.servos.angles(self.boards.pulses())
        self.servos.hold(start)
        self.data.qpos[self.twin.qpos] = start
        self.data.qpos[0:3] = (x / 100, y / 100, self.twin.stand_height + 0.002)
        self.data.qpos[3:7] = (math.cos(heading / 2), 0, 0, math.sin(heading / 2))
        self.data.ctrl[self.twin.actuators] = start
        mj.mj_forward(self.model, self.data)
        self.previous = None
        self.time = 0.0
        self.fell = False
        for _ in range(SETTLE_FRAMES):
            self._frame()
        self.time = 0.0

    # -- the host's side ---------------------------------------------------
    def cycle(self, behaviour: str) -> None:
        """One gait cycle of ``behaviour`` (or IDLE), with the resync STOP on a change."""
        if needs_resync(self.previous, behaviour):
            self.phase(ALL_STOP)
        for codes in PHASE_TABLE[behaviour]:
            self.phase(codes)
        self.previous = behaviour

    def phase(self, codes: tuple[int, ...]) -> None:
        """Strobe one word's codes and run until BUSY falls: the longest stroke's frames, then the
        one idle frame in which the host sees BUSY low and strobes the next word (the boards take
        it up at the next frame start, so that idle frame is the last of this phase's)."""
        self.boards.take_up(codes)
        while self._frame():  # the frame that returns False is the idle one
            pass

    # -- the boards' and the physics' side ---------------------------------
    def _frame(self) -> bool:
        """One 20 ms frame of the boards and of the physics; True if a board ran (BUSY)."""
        watched = self.on_frame is not None
        strokes = self.boards.strokes() if watched else ()
        busy = self.boards.frame()
        pulses = self.boards.pulses()
        self.servos.command(pulses)
        mj, model, data, ctrl = self.mj, self.model, self.data, self._ctrl
        for setpoint in self.servos.slew(self.steps_per_frame):
            ctrl[...] = setpoint
            mj.mj_step(model, data)
        self.time += self.steps_per_frame * model.opt.timestep
        if not self.fell and self._fallen():
            self.fell = True
        if watched:
            # What only a watcher needs (the strokes, the feet on the floor) is read for it alone.
            self.on_frame(FrameRecord(self.time, strokes if busy else (None,) * len(LEGS), pulses,  # type: ignore[misc]
                                      self.servos.target.copy(), self._feet_touching()))
        return busy

    def _contacts(self) -> list[list[int]]:
        """The geom id pairs of this step's contacts (one read of MuJoCo's contact list: a
        handful of pairs is quicker in Python than in numpy)."""
        return self.data.contact.geom.tolist()

    def _feet_touching(self) -> np.ndarray:
        touching = np.zeros(len(LEGS), dtype=bool)
        world, foot = self._world, self._foot_index
        for g1, g2 in self._contacts():
            if g1 in world and g2 in foot:
                touching[foot[g2]] = True
            elif g2 in world and g1 in foot:
                touching[foot[g1]] = True
        return touching

    def _fallen(self) -> bool:
        roll, pitch = self.tilt()
        if max(abs(roll), abs(pitch)) > FALL_TILT_DEG:
            return True
        floor, trunk = self.twin.floor, self._trunk_geoms
        return any((g1 == floor and g2 in trunk) or (g2 == floor and g1 in trunk) for g1, g2 in self._contacts())

    # -- reading the body --------------------------------------------------
    def pose(self) -> tuple[float, float, float]:
        """Trunk x, y (cm) and heading (rad, counter-clockwise from +x)."""
        w, x, y, z = self.data.qpos[3:7].tolist()  # Python floats: the same doubles, quicker math
        heading = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return float(self.data.qpos[0] * 100), float(self.data.qpos[1] * 100), heading

    def tilt(self) -> tuple[float, float]:
        """Roll and pitch of the trunk, degrees."""
        w, x, y, z = self.data.qpos[3:7].tolist()  # Python floats: the same doubles, quicker math
        roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
        pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
        return math.degrees(roll), math.degrees(pitch)

    def feet(self) -> np.ndarray:
        """World positions of the four feet, cm, shape (4, 3)."""
        return self.data.site_xpos[self.twin.foot_sites] * 100
