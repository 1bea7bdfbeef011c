"""Read servo frames off a board's pin history, and the reference model they must follow."""

from __future__ import annotations

from dataclasses import dataclass

from dogbot.hardware import protocol as p
from dogbot.hardware.hc11board import Board

ALL_JOINTS = p.JOINT_PINS[0] | p.JOINT_PINS[1] | p.JOINT_PINS[2]


@dataclass(frozen=True)
class Frame:
    """One 20 ms frame as seen on the pins: its start, three pulse widths and PB0."""

    start: int
    widths: tuple[int, ...]
    running: int


def frames(board: Board) -> list[Frame]:
    """Every complete frame: all three joint pins rise together, each falls once."""
    result = []
    previous = 0
    starts = []
    for index, edge in enumerate(board.edges):
        if edge.porta & ALL_JOINTS == ALL_JOINTS and previous & ALL_JOINTS == 0:
            starts.append((index, edge.cycle))
        previous = edge.porta
    for index, start in starts:
        widths = []
        for pin in p.JOINT_PINS:
            fall = next((e.cycle for e in board.edges[index + 1 :] if not e.porta & pin), None)
            if fall is None:
                break
            widths.append(fall - start)
        if len(widths) == 3:
            result.append(Frame(start, tuple(widths), board.pb0_at(start + p.PULSE_MIN_CYCLES)))
    return result


def clamp(position: int, joint: int) -> int:
    low, high = p.JOINT_LIMITS[joint]
    return min(max(position, low), high)


def primitive(start: tuple[int, ...], keyframes: tuple[tuple[int, ...], ...]) -> list[tuple[int, ...]]:
    """Positions of each frame of a stroke from ``start``, per the spec in legtables.KEYFRAMES."""
    poses = []
    current = tuple(start)
    for frames_, *targets in keyframes:
        begin = current
        for k in range(1, frames_ + 1):
            pose = []
            for joint, (s, t) in enumerate(zip(begin, targets)):
                step = abs(t - s) * k // frames_
                pose.append(clamp(s + step if t >= s else s - step, joint))
            current = tuple(pose)
            poses.append(current)
    return poses


def widths(pose: tuple[int, ...], *, right: bool) -> tuple[int, ...]:
    return tuple(p.pulse_cycles(position, right=right) for position in pose)


def first_after(all_frames: list[Frame], cycle: int) -> int:
    """Index of the first frame that starts after ``cycle``."""
    return next(i for i, frame in enumerate(all_frames) if frame.start > cycle)
