"""The twin's MJCF, generated from ``TwinSettings``, and the compiled model with its named parts.

``build_model(settings, walls=..., sensors=...)`` returns a ``TwinModel``: the
MuJoCo model and the indices a caller needs (joints and actuators in
``LEGS`` x (hip, shoulder, knee) order, the feet, the trunk, the floor, and
any walls and sensor geoms asked for), so that one model serves the gait
measurements and whole maze episodes alike.

Frames: world +x is the start heading, +y left, +z up, metres (dogbot's cm
are converted here). The trunk carries a free joint. Each leg is built in a
frame that points the leg along its local +y, so the shoulder and knee axes
are the same for all four legs and a positive joint angle always means what
the keyframes mean (hip forward, shoulder up, knee bent); only the hip axis
flips sign on the right, where "forward" is the mirror rotation. Joint angle
0 is the stand pose (``legtables.STAND``).

Contacts: the floor and walls collide with the robot, the robot's parts never
with each other (contype/conaffinity bits). Sensor geoms touch nothing; they
are there to be measured against walls (``mj_geomDistance``). Feet have
priority, so a foot-floor contact uses the foot's friction, which the
episode's noise may change per foot.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dogbot.legtables import LEGS
from dogbot.twin.engine import mujoco
from dogbot.twin.settings import TwinSettings

JOINTS = ("hip", "shoulder", "knee")
CM = 0.01

WORLD_BITS = 1  # floor and walls
ROBOT_BITS = 2  # every robot part; ROBOT & ROBOT == 0 keeps them apart

WALL_HEIGHT = 20.0
"""cm: walls stand well above the sensors and the body."""

Segment = tuple[float, float, float, float]


def is_right(leg: str) -> bool:
    """Odd leg ids are right-side legs, mirrored by the firmware."""
    return LEGS.index(leg) % 2 == 1


def is_front(leg: str) -> bool:
    return leg.endswith("F")


def leg_heading(settings: TwinSettings, leg: str) -> float:
    """The direction (rad, from +x) a leg points at the stand pose."""
    side = -1.0 if is_right(leg) else 1.0
    end = 1.0 if is_front(leg) else -1.0
    return side * math.radians(90.0 - end * settings.leg.splay)


@dataclass(frozen=True)
class TwinModel:
    model: Any  # mujoco.MjModel
    xml: str
    settings: TwinSettings
    qpos: np.ndarray
    """qpos address of each leg joint, shape (4, 3): LEGS x JOINTS."""
    dof: np.ndarray
    """qvel address of each leg joint, shape (4, 3)."""
    actuators: np.ndarray
    """Actuator id of each leg joint, shape (4, 3)."""
    feet: np.ndarray
    """Geom id of each foot, in LEGS order."""
    foot_sites: np.ndarray
    trunk: int
    """Body id of the trunk."""
    floor: int
    walls: tuple[int, ...]
    sensors: dict[str, int]
    """Geom id of each sensor segment, by sensor name."""
    stand_height: float
    """Trunk height (m) with the feet just on the floor at the stand pose."""


def _vec(*values: float) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _leg(parent: ET.Element, settings: TwinSettings, leg: str) -> None:
    geometry = settings.leg
    side = -1.0 if is_right(leg) else 1.0
    end = 1.0 if is_front(leg) else -1.0
    yaw = leg_heading(settings, leg) - math.pi / 2  # local +y along the leg
    hip = ET.SubElement(
        parent, "body", name=f"{leg}_coxa", pos=_vec(end * geometry.hip_x * CM, side * geometry.hip_y * CM, 0),
        euler=_vec(0, 0, yaw),
    )
    # Left: forward turns +y towards +x, about -z; a right leg is the mirror image.
    ET.SubElement(hip, "joint", name=f"{leg}_hip", axis=_vec(0, 0, side * -1.0))
    coxa = geometry.coxa * CM
    ET.SubElement(hip, "geom", name=f"{leg}_coxa", type="capsule", size=_vec(0.008), fromto=_vec(0, 0, 0, 0, coxa, 0),
                  mass=_vec(geometry.coxa_mass))
    femur_body = ET.SubElement(hip, "body", name=f"{leg}_femur", pos=_vec(0, coxa, 0))
    ET.SubElement(femur_body, "joint", name=f"{leg}_shoulder", axis="1 0 0")  # +y towards +z: up
    rise = math.radians(geometry.femur_rise)
    knee = (0.0, geometry.femur * CM * math.cos(rise), geometry.femur * CM * math.sin(rise))
    ET.SubElement(femur_body, "geom", name=f"{leg}_femur", type="capsule", size=_vec(0.008), fromto=_vec(0, 0, 0, *knee),
                  mass=_vec(geometry.femur_mass))
    tibia_body = ET.SubElement(femur_body, "body", name=f"{leg}_tibia", pos=_vec(*knee))
    ET.SubElement(tibia_body, "joint", name=f"{leg}_knee", axis="-1 0 0")  # -z towards -y: folded in
    tilt = math.radians(geometry.tibia_tilt)
    foot = (0.0, geometry.tibia * CM * math.sin(tilt), -geometry.tibia * CM * math.cos(tilt))
    ET.SubElement(tibia_body, "geom", name=f"{leg}_tibia", type="capsule", size=_vec(0.006), fromto=_vec(0, 0, 0, *foot),
                  mass=_vec(geometry.tibia_mass))
    ET.SubElement(tibia_body, "geom", name=f"{leg}_foot", type="sphere", size=_vec(geometry.foot_radius * CM), pos=_vec(*foot),
                  mass="0.005", priority="1", friction=_vec(settings.friction, 0.005, 0.0001), condim="3",
                  solref="0.005 1")
    ET.SubElement(tibia_body, "site", name=f"{leg}_foot", pos=_vec(*foot), size="0.005")


BUMPER_HEIGHT = 2.0
"""cm: the bumper frame's depth, at the trunk's mid height: clear of the floor at any tilt short of a fall."""


def _trunk(worldbody: ET.Element, settings: TwinSettings, sensors: Mapping[str, tuple[float, ...]],
           bumper: tuple[float, float] | None) -> ET.Element:
    body = settings.body
    trunk = ET.SubElement(worldbody, "body", name="trunk", pos="0 0 0.5")
    ET.SubElement(trunk, "freejoint", name="root")
    ET.SubElement(trunk, "geom", name="chassis", type="box", size=_vec(body.length / 2 * CM, body.width / 2 * CM, body.height / 2 * CM),
                  mass=_vec(body.mass - (body.stack_mass if body.stack_height > 0 else 0.0)), rgba="0.75 0.6 0.3 1")
    if body.stack_height > 0:
        ET.SubElement(trunk, "geom", name="stack", type="box",
                      size=_vec(body.stack_length / 2 * CM, body.stack_width / 2 * CM, body.stack_height / 2 * CM),
                      pos=_vec(0, 0, (body.height + body.stack_height) / 2 * CM), mass=_vec(max(body.stack_mass, 1e-6)),
                      rgba="0.2 0.45 0.2 1")
    ET.SubElement(trunk, "site", name="imu", size="0.01")
    if bumper is not None:
        # The frame the bumper bars hang on, round the feet: it, not a foot, meets a wall first, and it holds
        # the robot off the wall as the simulator's hull does. Massless, so the gait is the bare robot's.
        ET.SubElement(trunk, "geom", name="bumper", type="box", size=_vec(bumper[0] * CM, bumper[1] * CM, BUMPER_HEIGHT / 2 * CM),
                      mass="0", rgba="0.3 0.3 0.8 0.3")
    for name, (x1, y1, x2, y2, radius) in sensors.items():
        # Sensors touch nothing: they are measured against walls, so they never push.
        ET.SubElement(trunk, "geom", name=f"sensor_{name}", type="capsule", size=_vec(radius * CM),
                      fromto=_vec(x1 * CM, y1 * CM, 0, x2 * CM, y2 * CM, 0), contype="0", conaffinity="0",
                      mass="0", group="3", rgba="0.9 0.1 0.1 0.6")
    return trunk


def _walls(worldbody: ET.Element, walls: Sequence[Segment], thickness: float) -> None:
    for index, (x1, y1, x2, y2) in enumerate(walls):
        length = math.hypot(x2 - x1, y2 - y1) + thickness
        ET.SubElement(worldbody, "geom", name=f"wall_{index}", type="box",
                      size=_vec(length / 2 * CM, thickness / 2 * CM, WALL_HEIGHT / 2 * CM),
                      pos=_vec((x1 + x2) / 2 * CM, (y1 + y2) / 2 * CM, WALL_HEIGHT / 2 * CM),
                      euler=_vec(0, 0, math.atan2(y2 - y1, x2 - x1)), contype=str(WORLD_BITS), conaffinity=str(ROBOT_BITS),
                      friction="0.3 0.005 0.0001", rgba="0.3 0.3 0.3 1")


def mjcf(settings: TwinSettings, walls: Sequence[Segment] = (), wall_thickness: float = 1.0,
         sensors: Mapping[str, tuple[float, ...]] | None = None, bumper: tuple[float, float] | None = None) -> str:
    """The model as MJCF text (cm in, metres out)."""
    servo = settings.servo
    root = ET.Element("mujoco", model="dogbot")
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    # Elliptic cones with a high impratio keep stance feet from creeping (MuJoCo's advice for legged robots).
    ET.SubElement(root, "option", timestep=_vec(settings.timestep), integrator="implicitfast", cone="elliptic", impratio="10")
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "geom", contype=str(ROBOT_BITS), conaffinity=str(WORLD_BITS), friction="0.5 0.005 0.0001", rgba="0.5 0.5 0.55 1")
    ET.SubElement(default, "joint", type="hinge", damping=_vec(servo.damping), armature=_vec(servo.armature))
    ET.SubElement(default, "position", kp=_vec(servo.kp), forcerange=_vec(-servo.torque_nm, servo.torque_nm))
    worldbody = ET.SubElement(root, "worldbody")
    ET.SubElement(worldbody, "light", pos="0 0 3", dir="0 0 -1", directional="true")
    ET.SubElement(worldbody, "geom", name="floor", type="plane", size="10 10 0.1", contype=str(WORLD_BITS),
                  conaffinity=str(ROBOT_BITS), friction="0.5 0.005 0.0001", rgba="0.85 0.85 0.8 1")
    _walls(worldbody, walls, wall_thickness)
    trunk = _trunk(worldbody, settings, sensors or {}, bumper)
    for leg in LEGS:
        _leg(trunk, settings, leg)
    actuators = ET.SubElement(root, "actuator")
    for leg in LEGS:
        for joint in JOINTS:
            ET.SubElement(actuators, "position", name=f"{leg}_{joint}", joint=f"{leg}_{joint}")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def build_model(settings: TwinSettings, walls: Sequence[Segment] = (), wall_thickness: float = 1.0,
                sensors: Mapping[str, tuple[float, ...]] | None = None,
                bumper: tuple[float, float] | None = None) -> TwinModel:
    """Compile the twin, with ``walls`` (cm segments, standing on the floor), ``sensors``
    (name -> (x1, y1, x2, y2, radius) in the robot frame, cm, e.g. ``robot.SENSOR_SEGMENTS``)
    and a ``bumper`` frame of these half length and half width (cm) that the bars ring."""
    mj = mujoco()
    xml = mjcf(settings, walls, wall_thickness, sensors, bumper)
    model = mj.MjModel.from_xml_string(xml)

    def joint(name: str) -> int:
        return mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, name)

    ids = np.array([[joint(f"{leg}_{j}") for j in JOINTS] for leg in LEGS])
    geom = lambda name: mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, name)  # noqa: E731
    feet = np.array([geom(f"{leg}_foot") for leg in LEGS])
    data = mj.MjData(model)
    mj.mj_forward(model, data)
    trunk = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "trunk")
    lowest = min(data.geom_xpos[g][2] - model.geom_size[g][0] for g in feet)
    return TwinModel(
        model=model,
        xml=xml,
        settings=settings,
        qpos=model.jnt_qposadr[ids],
        dof=model.jnt_dofadr[ids],
        actuators=np.array([[mj.mj_name2id(model, mj.mjtObj.mjOBJ_ACTUATOR, f"{leg}_{j}") for j in JOINTS] for leg in LEGS]),
        feet=feet,
        foot_sites=np.array([mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, f"{leg}_foot") for leg in LEGS]),
        trunk=trunk,
        floor=geom("floor"),
        walls=tuple(geom(f"wall_{i}") for i in range(len(walls))),
        sensors={name: geom(f"sensor_{name}") for name in (sensors or {})},
        stand_height=float(data.xpos[trunk][2] - lowest),
    )


def foot_lift(settings: TwinSettings, angles: np.ndarray) -> np.ndarray:
    """How high (cm) joint angles (rad, (..., 3): hip, shoulder, knee; 0 = stand) put each foot
    above its stand height, in the leg's own frame (the trunk level)."""
    leg = settings.leg
    rise, tilt = math.radians(leg.femur_rise), math.radians(leg.tibia_tilt)
    shoulder, knee = angles[..., 1], angles[..., 2]

    def height(s: np.ndarray | float, k: np.ndarray | float) -> np.ndarray:
        return leg.femur * np.sin(rise + s) - leg.tibia * np.cos(tilt + s - k)

    return height(shoulder, knee) - height(0.0, 0.0)
