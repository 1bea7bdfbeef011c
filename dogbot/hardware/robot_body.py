"""The robot behind a link as an episode body: one program step = one gait cycle.

Before a cycle whose behaviour differs from the previous cycle's, the body
strobes the resync all-STOP phase (``gaits.RESYNC``): the legs' phase bits are
back at their start phases whatever a lost or extra strobe did to them.

``HardwareBody`` implements the episode runner's ``Body`` protocol, so a
replay on the robot runs through the same ``run_episode`` as evolution. Its
pose comes from an optional ``Tracker``: the virtual robot is its own tracker
(and, as a referee, judges the episode); the real robot has neither, so its
poses are NaN, the goal is never "reached", and the episode ends on the step
limit, the dead condition or Ctrl-C.
"""

from __future__ import annotations

import math
from typing import Protocol

from dogbot.errors import HardwareError
from dogbot.hardware.gaits import CYCLES, RESYNC, Phase, needs_resync
from dogbot.hardware.link import Link
from dogbot.robot import Observation

BUSY_MARGIN_S = 0.5
"""Slack on top of a phase's nominal time before BUSY counts as stuck: covers
servo lag and host scheduling, and is still well under the boards' 1 s watchdog."""


class Tracker(Protocol):
    """Something that knows the robot's pose in the maze (a camera, or the simulator)."""

    def reset(self, seed: int | None = None) -> None: ...

    def pose(self) -> tuple[float, float, float]: ...


class HardwareBody:
    """Runs behaviours as gait cycles over ``link``; ``tracker`` supplies the pose, if any."""

    def __init__(self, link: Link, tracker: Tracker | None = None, *, busy_margin: float = BUSY_MARGIN_S) -> None:
        self.link = link
        self.tracker = tracker
        self.busy_margin = busy_margin
        self.halt_error: Exception | None = None
        """Set when the last halt could not write STOP (the port is gone)."""
        self.previous: str | None = None
        """The behaviour of the last cycle played (None: the legs are at their start phase)."""

    @property
    def simulator(self) -> object | None:
        """The simulated robot behind the link (``--port sim``: the virtual board's), None on hardware."""
        return getattr(self.tracker, "sim", None)

    def _observe(self) -> Observation:
        sensors = self.link.read_sensors()
        if self.tracker is None:
            return Observation(sensors, math.nan, math.nan, math.nan)
        return Observation(sensors, *self.tracker.pose())

    def _run_phase(self, phase: Phase) -> None:
        self.link.send(phase.word)
        self.link.wait_started()
        self.link.wait_idle(phase.seconds + self.busy_margin)

    def reset(self, seed: int | None = None) -> Observation:
        """Stop the legs (every phase bit at its start), let them settle, then (re)start the tracker's episode."""
        self.previous = None
        self._run_phase(RESYNC)
        if self.tracker is not None:
            self.tracker.reset(seed)
        return self._observe()

    def step(self, action: str) -> Observation:
        if needs_resync(self.previous, action):
            self._run_phase(RESYNC)
        for phase in CYCLES[action]:
            self._run_phase(phase)
        self.previous = action
        return self._observe()

    def halt(self) -> None:
        """All-STOP, strobed. Never raises: it runs in the runner's ``finally``, where an
        exception would hide the one that got us here; a failure is kept in ``halt_error``."""
        self.halt_error = None
        self.previous = None  # STOP resets the phase bits (a failed write: the watchdog does)
        try:
            self.link.stop()
        except (OSError, HardwareError) as error:
            self.halt_error = error
