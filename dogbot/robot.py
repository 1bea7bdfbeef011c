"""The robot itself, below every other layer: its body, its six touch sensors,
its pose and what it observes. Maze, simulator, episode runner and hardware
link all speak of the robot in these terms.

Robot frame: origin at the body centre, +x forward (the nose), +y to the left,
units cm. The chassis is the paper's 30 cm long by 23 cm wide box; the legs
stand out from it, so what meets a wall is the box round the feet, 35 x 28 cm
(the MuJoCo twin's feet, as ``dogbot twin gaits`` measures them, reach 13.9 cm
to the side and 17.3 cm ahead in any behaviour). The bumper bars ring that box, on
standoffs from the chassis, so a wall that meets a foot's side of the robot
touches a bar first, in the simulator and on the twin alike (with the bars on
the chassis, a foot met the wall first and the side bars hardly ever fired on
the twin). The sensors, numbered as in the paper's figure 1:

    SL  (0)  left front feeler, from the nose's left corner reaching ahead
    SR  (1)  right front feeler
    TS1 (2)  front bumper bar
    TS2 (3)  right bumper bar
    TS3 (4)  rear bumper bar
    TS4 (5)  left bumper bar

Each sensor is a thin segment (x1, y1, x2, y2, radius). Bumper bars sit just
outside the hull, so a wall that meets a side of the hull touches its bar first;
they stop 2 cm short of the corners so that a wall met head-on does not also
fire the side bars. So a corner of the hull is blind: a wall's face or end met
there, within 2 cm of the corner, touches the hull with no sensor reading (in
about 5 % of the steps where the hull touches a wall, random programs in the
U-turn maze 1, measured with the bars on the chassis; the hull still stops the robot). The real robot's bars have ends too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final, NamedTuple

from dogbot.vocabulary import SENSORS, SensorTuple

CHASSIS_LENGTH: Final = 30.0
CHASSIS_WIDTH: Final = 23.0
"""The paper's 30 x 23 cm body (the twin's trunk, ``twin.body``)."""

LENGTH: Final = 35.0
WIDTH: Final = 28.0
"""The robot's footprint, the box round its feet: what meets a wall, and what the bars ring."""
MASS: Final = 1.5  # kg
MOMENT: Final = MASS * (LENGTH**2 + WIDTH**2) / 12
"""kg cm^2: the simulated body's moment of inertia about its centre, a uniform box of the footprint."""

HALF_L: Final = LENGTH / 2
HALF_W: Final = WIDTH / 2

FEELER_REACH: Final = 5.0
"""How far the feelers reach ahead of the nose (cm)."""

BAR_GAP: Final = 0.4
"""Distance of a bumper bar's axis outside the hull (cm)."""

SENSOR_RADIUS: Final = 0.5
"""Thickness radius of every sensor segment (cm)."""

_CORNER_INSET: Final = 2.0

SensorSegment = tuple[float, float, float, float, float]

SENSOR_SEGMENTS: Final[dict[str, SensorSegment]] = {
    "SL": (HALF_L, HALF_W - 3.0, HALF_L + FEELER_REACH, HALF_W - 1.0, SENSOR_RADIUS),
    "SR": (HALF_L, -(HALF_W - 3.0), HALF_L + FEELER_REACH, -(HALF_W - 1.0), SENSOR_RADIUS),
    "TS1": (HALF_L + BAR_GAP, -(HALF_W - _CORNER_INSET), HALF_L + BAR_GAP, HALF_W - _CORNER_INSET, SENSOR_RADIUS),
    "TS2": (HALF_L - _CORNER_INSET, -(HALF_W + BAR_GAP), -(HALF_L - _CORNER_INSET), -(HALF_W + BAR_GAP), SENSOR_RADIUS),
    "TS3": (-(HALF_L + BAR_GAP), -(HALF_W - _CORNER_INSET), -(HALF_L + BAR_GAP), HALF_W - _CORNER_INSET, SENSOR_RADIUS),
    "TS4": (HALF_L - _CORNER_INSET, HALF_W + BAR_GAP, -(HALF_L - _CORNER_INSET), HALF_W + BAR_GAP, SENSOR_RADIUS),
}
assert tuple(SENSOR_SEGMENTS) == SENSORS

HULL: Final = ((HALF_L, HALF_W), (-HALF_L, HALF_W), (-HALF_L, -HALF_W), (HALF_L, -HALF_W))
"""Body outline, counter-clockwise."""

CLEARANCE: Final = HALF_W
"""Smallest distance from the centre to the hull: the radius free space is checked with."""

REACH: Final = max(
    *(math.hypot(x, y) for x, y in HULL),
    *(math.hypot(x, y) + seg[4] for seg in SENSOR_SEGMENTS.values() for x, y in (seg[:2], seg[2:4])),
)
"""Radius of the smallest circle round the centre holding the hull and every sensor (cm):
a wall farther than this touches nothing, whatever the heading."""


def _extent() -> tuple[float, float, float]:
    """The robot-frame box [x_min, x_max] x [-y_max, y_max] holding the hull and every sensor."""
    xs = [x for x, _ in HULL]
    ys = [abs(y) for _, y in HULL]
    for x1, y1, x2, y2, r in SENSOR_SEGMENTS.values():
        xs += [x1 - r, x1 + r, x2 - r, x2 + r]
        ys += [abs(y1) + r, abs(y2) + r]
    return min(xs), max(xs), max(ys)


def _cover(pieces: int) -> tuple[tuple[float, ...], float]:
    """Circles on the body axis whose union holds the box of ``_extent``: the box cut
    into ``pieces`` equal slabs along x, each inside the circle through its corners."""
    x_min, x_max, y_max = _extent()
    width = (x_max - x_min) / pieces
    centres = tuple(x_min + (i + 0.5) * width for i in range(pieces))
    return centres, math.hypot(width / 2, y_max)


COVER_CENTRES, COVER_RADIUS = _cover(3)
"""Three circles (robot-frame x of their centres on the body axis, common radius in cm)
that together hold the hull and every sensor: a wall farther than ``COVER_RADIUS`` from
all three centres touches nothing. Tighter than one circle of ``REACH``, so the
simulator recognises contact-free cycles in narrow corridors too."""


@dataclass(frozen=True)
class Pose:
    x: float
    y: float
    heading: float  # radians, counter-clockwise from +x


class Observation(NamedTuple):
    """The six touch sensors (order of vocabulary.SENSORS) and the robot's pose.

    ``heading`` is in radians, counter-clockwise from +x, and not wrapped: it
    accumulates, so the rotation of a step is a plain difference. A body that
    cannot know its pose (the real robot without a tracker) reports NaN.
    """

    sensors: SensorTuple
    x: float
    y: float
    heading: float
