"""The four leg boards as the firmware runs them, frame by frame, in Python.

This is ``firmware/legs.s`` at the level of its servo outputs: a latched code
is taken up at the next frame start; it picks a stroke by the leg's phase bit
(``legtables.stroke_of``) and toggles the bit (``legtables.phase_after``);
STOP and the invalid code 3 reset the bit to the leg's start phase. Each
keyframe interpolates from wherever the joints are, ``start +- |target -
start| * k // n`` (truncated toward the start), every joint is clamped to
``JOINT_LIMITS`` every frame, and a right leg's pulse is mirrored, 250 - p.
A board is "running" (its PB0, part of BUSY) in exactly the frames whose
pulses belong to a stroke.

``Tables`` bundles the numbers the boards run, by default ``dogbot.legtables``;
the twin's tuning passes candidate keyframes through the same code.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from dogbot import legtables
from dogbot.legtables import INVALID, LEGS, POSITION_MAX, STOP

Keyframe = tuple[int, int, int, int]  # frames, hip, shoulder, knee


@dataclass(frozen=True)
class Tables:
    """What a leg board's EEPROM holds and how it reads a latched code."""

    keyframes: Mapping[int, tuple[Keyframe, ...]] = field(default_factory=lambda: legtables.KEYFRAMES)
    joint_limits: tuple[tuple[int, int], ...] = legtables.JOINT_LIMITS
    stand: tuple[int, int, int] = legtables.STAND
    stroke_of: Callable[[int, int], int] = legtables.stroke_of
    phase_after: Callable[[int, int, str], int] = legtables.phase_after
    start_phase: Mapping[str, int] = field(default_factory=lambda: legtables.START_PHASE)

    def frames(self, stroke: int) -> int:
        return sum(keyframe[0] for keyframe in self.keyframes[stroke])


Positions = tuple[int, int, int]


@lru_cache(maxsize=1024)
def stroke_frames(keyframes: tuple[Keyframe, ...], start: Positions,
                  limits: tuple[tuple[int, int], ...]) -> tuple[Positions, ...]:
    """Each frame's joint positions of a stroke begun at ``start``, as ``legs.s`` interpolates
    them: each keyframe from where the previous one left the joints, clamped every frame.

    A stroke's frames depend on nothing else, and a gait starts its strokes from a
    handful of poses, so they are computed once per start, not every frame."""
    frames_out = []
    positions = start
    for frames, *targets in keyframes:
        begin = positions
        for k in range(1, frames + 1):
            positions = tuple(  # type: ignore[assignment]
                min(max(origin + abs(target - origin) * k // frames if target >= origin
                        else origin - abs(target - origin) * k // frames, low), high)
                for origin, target, (low, high) in zip(begin, targets, limits)
            )
            frames_out.append(positions)
    return tuple(frames_out)


class LegBoard:
    """One leg's board: its phase bit, its current stroke's frames and its joint positions (left-leg frame)."""

    def __init__(self, leg: str, tables: Tables) -> None:
        self.leg = leg
        self.right = LEGS.index(leg) % 2 == 1
        self.tables = tables
        self._limits = tuple(tuple(limit) for limit in tables.joint_limits)
        self.reset()

    def reset(self) -> None:
        """Power-up: the stand pose, the start phase, nothing running."""
        self.positions: Positions = tuple(self.tables.stand)  # type: ignore[assignment]
        self.phase = self.tables.start_phase[self.leg]
        self.stroke: int | None = None
        self._frames: tuple[Positions, ...] = ()
        self._next = 0

    def take_up(self, code: int) -> None:
        """A latched code, taken up at a frame start (code 3 runs STOP, as in the firmware)."""
        code = STOP if code == INVALID else code
        self.stroke = self.tables.stroke_of(code, self.phase)
        self.phase = self.tables.phase_after(code, self.phase, self.leg)
        keyframes = tuple(tuple(keyframe) for keyframe in self.tables.keyframes[self.stroke])
        self._frames = stroke_frames(keyframes, self.positions, self._limits)  # type: ignore[arg-type]
        self._next = 0

    @property
    def running(self) -> bool:
        return self._next < len(self._frames)

    def frame(self) -> bool:
        """Advance one 20 ms frame; True if this frame's pulses belong to a stroke (PB0 high)."""
        if self._next >= len(self._frames):
            return False
        self.positions = self._frames[self._next]
        self._next += 1
        return True

    def pulse_positions(self) -> tuple[int, int, int]:
        """The positions the servos are sent: mirrored (250 - p) on a right leg."""
        if self.right:
            return tuple(POSITION_MAX - p for p in self.positions)  # type: ignore[return-value]
        return self.positions


class LegBoards:
    """The four boards behind one strobe line, in ``LEGS`` order."""

    def __init__(self, tables: Tables | None = None) -> None:
        self.tables = tables or Tables()
        self.boards = [LegBoard(leg, self.tables) for leg in LEGS]

    def reset(self) -> None:
        for board in self.boards:
            board.reset()

    def take_up(self, codes: tuple[int, ...]) -> None:
        for board, code in zip(self.boards, codes):
            board.take_up(code)

    def frame(self) -> bool:
        """One frame of all four boards; True while any runs (BUSY)."""
        return any([board.frame() for board in self.boards])

    @property
    def busy(self) -> bool:
        return any(board.running for board in self.boards)

    def pulses(self) -> np.ndarray:
        """Pulse positions, shape (4, 3): LEGS x (hip, shoulder, knee)."""
        return np.array([board.pulse_positions() for board in self.boards])

    def strokes(self) -> tuple[int | None, ...]:
        return tuple(board.stroke if board.running else None for board in self.boards)
