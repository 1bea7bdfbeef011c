"""Hobby servos: pulse positions to horn angles, a setpoint that slews at the servo's speed.

A servo turns its horn ``deg_per_unit`` per position unit about the pulse of
the stand pose; its own calibration error (an offset, drawn per episode) and
the robot's trims add to that. Right legs get mirrored pulses from the
firmware (250 - p) and carry mirror-mounted servos, so for them a larger
pulse turns the joint the other way: the two mirrorings cancel and both
sides move alike in the keyframes' sense.

The servo's internal setpoint moves towards the commanded angle no faster
than ``speed_rad_s`` per physics step (a hobby servo slews at its rated speed, e.g. 0.20 s per
60 deg); the MuJoCo position actuator pulls the joint to that setpoint with
its proportional gain, limited to the stall torque (``forcerange``).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from dogbot.legtables import LEGS, POSITION_MAX, STAND
from dogbot.twin.settings import TwinSettings


def sense() -> np.ndarray:
    """+1 on a left leg, -1 on a right one, shape (4, 1)."""
    return np.array([[-1.0] if LEGS.index(leg) % 2 else [1.0] for leg in LEGS])


def stand_pulses() -> np.ndarray:
    """The stand pose as pulses, shape (4, 3)."""
    stand = np.array(STAND, dtype=float)
    return np.array([POSITION_MAX - stand if LEGS.index(leg) % 2 else stand for leg in LEGS])


class Servos:
    """The twelve servos: commanded angles from pulses, and the slewing setpoints."""

    def __init__(self, settings: TwinSettings, offsets: np.ndarray) -> None:
        """``offsets``: each joint's calibration error, rad, shape (4, 3)."""
        servo = settings.servo
        gain = np.ones((len(LEGS), 3))
        gain[:, 0] = [settings.trim.gain(leg) for leg in LEGS]
        self._scale = sense() * gain * math.radians(servo.deg_per_unit)
        self._zero = stand_pulses()
        trims = np.radians([settings.trim.offsets(leg) for leg in LEGS])
        self._offset = trims + offsets
        self.setpoint = self._offset.copy()
        self.target = self._offset.copy()
        self._delta = np.empty_like(self.setpoint)
        self._high = np.full_like(self.setpoint, servo.speed_rad_s * settings.timestep)  # rad per physics step
        self._low = -self._high

    def angles(self, pulses: np.ndarray) -> np.ndarray:
        """Joint angles (rad, 0 = stand, keyframe sense) the servos seek for these pulses."""
        return (pulses - self._zero) * self._scale + self._offset

    def command(self, pulses: np.ndarray) -> None:
        """A new frame's pulses (shape (4, 3))."""
        self.target = self.angles(pulses)

    def hold(self, angles: np.ndarray) -> None:
        """Put the setpoints (and targets) at ``angles`` at once: the pose at power-up."""
        self.setpoint[:] = angles
        self.target = angles.copy()

    def slew(self, steps: int) -> Iterator[np.ndarray]:
        """Advance the setpoints one physics step at a time, ``steps`` of them, yielding them
        after each (rad, (4, 3); the same array each time, changed in place).

        Each step is ``setpoint += clip(target - setpoint, -slew, slew)``, clip done as
        min then max against preset bands (the same for a symmetric band), in place, so
        that a frame allocates nothing; once a step moves no setpoint, the rest hold."""
        setpoint, delta, high, low = self.setpoint, self._delta, self._high, self._low
        for step in range(steps):
            np.subtract(self.target, setpoint, out=delta)
            np.minimum(delta, high, out=delta)
            np.maximum(delta, low, out=delta)
            setpoint += delta  # (even a zero step: it turns a -0.0 into 0.0, as the rule does)
            yield setpoint
            if not np.count_nonzero(delta):
                for _ in range(step + 1, steps):
                    yield setpoint
                return
