"""Measure what each behaviour does in the twin: per-cycle motion, tilt, falls, dragging feet.

For every noise seed the robot is reset (its own servo offsets and foot
friction), walks one warm-up cycle of the behaviour (the first cycle after a
reset starts from the stand pose, half a stride short), then ``cycles``
measured cycles. Each cycle's start and end poses are kept, so callers can
fit the simulator's arc model to them exactly as ``dogbot calibrate`` fits a
real robot's. A robot that falls is counted and stood up again (a fresh
reset) before the next cycle.

Dragging: a swinging foot drags in a frame of an air stroke when the firmware
commands it at least ``AIR_LIFT_CM`` above its stand height and it touches
the floor at the frame's end. The share is dragging frames over such frames,
all legs and seeds pooled.

Foot reach: how far any foot's sphere comes from the trunk's centre, sideways
and ahead, in the trunk's heading frame over every measured frame. The
touch bars ring the robot's 35 x 28 cm footprint (``dogbot.robot``); a
foot that reaches past a bar meets a wall before the bar does.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dogbot.legtables import AIR_BACK, AIR_FORWARD
from dogbot.twin.legboard import Tables
from dogbot.twin.model import TwinModel, build_model, foot_lift
from dogbot.twin.settings import TwinSettings
from dogbot.twin.walker import FrameRecord, Walker
from dogbot.vocabulary import ACTIONS

AIR_LIFT_CM = 1.0
"""A frame of an air stroke counts as airborne once the commanded foot is this high."""

WARMUP_CYCLES = 1

Pose = tuple[float, float, float]


@dataclass
class BehaviourGait:
    """One behaviour measured over all seeds."""

    behaviour: str
    cycles: list[tuple[Pose, Pose]] = field(default_factory=list)
    """(start, end) pose of every measured cycle: x, y cm, heading rad."""
    robots: list[int] = field(default_factory=list)
    """Which robot walked each cycle: its noise seed (a robot stood up after a fall is a fresh one)."""
    max_roll_deg: float = 0.0
    max_pitch_deg: float = 0.0
    falls: int = 0
    air_frames: int = 0
    dragging_frames: int = 0
    side_reach_cm: float = 0.0
    """The farthest any foot's sphere came from the centre line, either side."""
    front_reach_cm: float = 0.0
    """The farthest any foot's sphere came ahead of the trunk's centre."""

    def body_motions(self) -> np.ndarray:
        """Per cycle: dx, dy (cm, in the body frame at the cycle's start) and dyaw (rad)."""
        rows = []
        for (x0, y0, h0), (x1, y1, h1) in self.cycles:
            c, s = math.cos(h0), math.sin(h0)
            rows.append((c * (x1 - x0) + s * (y1 - y0), -s * (x1 - x0) + c * (y1 - y0), math.remainder(h1 - h0, math.tau)))
        return np.array(rows).reshape(-1, 3)

    @property
    def drag(self) -> float:
        return self.dragging_frames / self.air_frames if self.air_frames else 0.0

    def summary(self) -> dict[str, float | int]:
        """The issue's figures: means and sds of dx, dy, dyaw; tilt; falls; drag share."""
        m = self.body_motions()
        sd = [statistics.stdev(m[:, i]) if len(m) > 1 else 0.0 for i in range(3)]
        mean = m.mean(axis=0) if len(m) else np.full(3, math.nan)  # every cycle fell: no motion
        return {
            "dx": float(mean[0]), "dy": float(mean[1]), "dyaw": float(mean[2]),
            "dx_sd": sd[0], "dy_sd": sd[1], "dyaw_sd": sd[2],
            "max_roll_deg": self.max_roll_deg, "max_pitch_deg": self.max_pitch_deg,
            "falls": self.falls, "drag": self.drag,
            "side_reach_cm": self.side_reach_cm, "front_reach_cm": self.front_reach_cm,
        }


class _Observer:
    """Watches every frame of the measured cycles: airborne and dragging frames, the largest tilt."""

    def __init__(self, walker: Walker, gait: BehaviourGait) -> None:
        self.walker = walker
        self.settings = walker.settings
        self.gait = gait

    def __call__(self, record: FrameRecord) -> None:
        if self.walker.fell:
            return
        roll, pitch = self.walker.tilt()
        self.gait.max_roll_deg = max(self.gait.max_roll_deg, abs(roll))
        self.gait.max_pitch_deg = max(self.gait.max_pitch_deg, abs(pitch))
        self._reach()
        swinging = [leg for leg, stroke in enumerate(record.strokes) if stroke in (AIR_FORWARD, AIR_BACK)]
        if not swinging:
            return  # (the foot heights are only asked of legs in an air stroke)
        lift = foot_lift(self.settings, record.commanded)
        for leg in swinging:
            if lift[leg] >= AIR_LIFT_CM:
                self.gait.air_frames += 1
                self.gait.dragging_frames += bool(record.touching[leg])

    def _reach(self) -> None:
        x, y, heading = self.walker.pose()
        feet = self.walker.feet()[:, :2] - (x, y)
        c, s = math.cos(heading), math.sin(heading)
        ahead = c * feet[:, 0] + s * feet[:, 1]
        aside = -s * feet[:, 0] + c * feet[:, 1]
        radius = self.settings.leg.foot_radius
        self.gait.side_reach_cm = max(self.gait.side_reach_cm, float(np.abs(aside).max()) + radius)
        self.gait.front_reach_cm = max(self.gait.front_reach_cm, float(ahead.max()) + radius)


def episode_seeds(seed: int, count: int) -> list[int]:
    """``count`` independent noise seeds derived from one config seed."""
    return [int(s) for s in np.random.SeedSequence(seed).generate_state(count)]


def measure(settings: TwinSettings, *, behaviours: Sequence[str] = ACTIONS, cycles: int = 100, seeds: int = 5,
            seed: int = 0, tables: Tables | None = None, model: TwinModel | None = None) -> dict[str, BehaviourGait]:
    """Run ``cycles`` cycles of each behaviour for each of ``seeds`` noise seeds."""
    model = model or build_model(settings)
    walker = Walker(model, tables)
    results = {}
    for behaviour in behaviours:
        gait = BehaviourGait(behaviour)
        observer = _Observer(walker, gait)
        for episode_seed in episode_seeds(seed, seeds):
            _walk(walker, gait, observer, behaviour, episode_seed, cycles)
        results[behaviour] = gait
    return results


def _walk(walker: Walker, gait: BehaviourGait, observer: _Observer, behaviour: str, seed: int, cycles: int) -> None:
    walker.on_frame = None
    walker.reset(seed)
    restarts = 0
    for _ in range(WARMUP_CYCLES):
        walker.cycle(behaviour)
    for _ in range(cycles):
        start = walker.pose()
        walker.on_frame = observer
        walker.cycle(behaviour)
        walker.on_frame = None
        if walker.fell:
            gait.falls += 1
            restarts += 1
            walker.reset(seed + restarts)  # stood up again: a fresh robot
            continue
        gait.cycles.append((start, walker.pose()))
        gait.robots.append(seed + restarts)
