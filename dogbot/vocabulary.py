"""The robot's vocabulary, shared by every package: sensor names and behaviours.

The order of SENSORS is the order of the sensor tuple everywhere (observations,
truth tables, the hardware link): index 0 is SL, index 5 is TS4, as numbered in
the paper's figure 1.
"""

from typing import Final

SENSORS: Final = ("SL", "SR", "TS1", "TS2", "TS3", "TS4")
"""Front feelers left/right, then bumper bars front, right, rear, left."""

ACTIONS: Final = ("FORW", "BACK", "LEFT", "RIGHT")
"""The four arbitrators (robot behaviours) a program can choose."""

IDLE: Final = "STOP"
"""What a body does when a program chooses no behaviour this step (loose typing:
a sensor terminal in an action position). All legs hold still for one cycle."""

SIM: Final = "sim"
TWIN: Final = "twin"
BODIES: Final = (SIM, TWIN)
"""The bodies an experiment can run its episodes on without a robot: the pymunk
simulator and the MuJoCo twin (``dogbot validate --body``, ``dogbot replay --port twin``)."""

SensorTuple = tuple[bool, bool, bool, bool, bool, bool]


def sensor_index(sensors: SensorTuple) -> int:
    """The 6-bit number of a sensor reading: bit i is SENSORS[i]."""
    index = 0
    for bit, value in enumerate(sensors):
        if value:
            index |= 1 << bit
    return index


def sensors_from_index(index: int) -> SensorTuple:
    """Inverse of sensor_index."""
    return tuple(bool(index >> bit & 1) for bit in range(len(SENSORS)))  # type: ignore[return-value]
