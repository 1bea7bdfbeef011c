"""A walker frame callback that keeps what a picture of the twin needs, frame by frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dogbot.twin.walker import FrameRecord, Walker


@dataclass
class Trace:
    """Per frame: time s, trunk pose (x, y cm, heading rad), feet (4, 3) cm, feet touching,
    commanded and actual joint angles (4, 3) rad; ``cycle_starts``: frame indices of cycles."""

    walker: Walker
    times: list[float] = field(default_factory=list)
    poses: list[tuple[float, float, float]] = field(default_factory=list)
    feet: list[np.ndarray] = field(default_factory=list)
    touching: list[np.ndarray] = field(default_factory=list)
    commanded: list[np.ndarray] = field(default_factory=list)
    actual: list[np.ndarray] = field(default_factory=list)
    cycle_starts: list[int] = field(default_factory=list)

    def __call__(self, record: FrameRecord) -> None:
        self.times.append(record.time)
        self.poses.append(self.walker.pose())
        self.feet.append(self.walker.feet())
        self.touching.append(record.touching)
        self.commanded.append(record.commanded)
        self.actual.append(self.walker.data.qpos[self.walker.twin.qpos].copy())

    def mark_cycle(self) -> None:
        self.cycle_starts.append(len(self.times))
