"""The ``twin:`` config section: the MuJoCo twin's body, legs, servos, floor and noise.

The paper gives the body's size (23 x 30 cm) and weight (1.5 kg) and says
twelve Futaba servos drive the legs; everything else here is an assumption,
stated with its reason in docs/twin.md, which also says which results depend
on it. Lengths are in cm, masses in kg, angles in degrees (the firmware's own
units where it has them), as in the rest of dogbot; the model builder
converts to SI.

Leg layout (``leg.layout: sprawled``): each leg hangs from a hip servo whose
axis is vertical, so "hip" swings the whole leg fore and aft in the
horizontal plane; the shoulder servo at the end of a short bracket (the
coxa) lifts the femur about a horizontal axis along the body; the knee
servo at the femur's end folds the tibia under it. Positions grow in the
direction the keyframes mean: hip forward, shoulder up, knee bent (tibia
folded in towards the body), in a left leg; a right leg is the mirror image.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator

from dogbot.legtables import FRAME_S as SERVO_FRAME_S
from dogbot.legtables import LEGS
from dogbot.validation import Schema


class BodySettings(Schema):
    """The trunk: the paper's 30 x 23 cm box; its height and mass split are assumptions."""

    length: float = Field(30.0, gt=0)
    width: float = Field(23.0, gt=0)
    height: float = Field(6.0, gt=0)
    """The chassis box; the paper's 25 cm overall height includes the knees and the boards on top."""
    mass: float = Field(1.0, gt=0)
    """Chassis, five boards, hip servos and cabling: the paper's 1.5 kg less the four legs."""
    stack_height: float = Field(8.0, ge=0)
    """The board stack on top of the chassis, a box of ``stack_length`` x ``stack_width``."""
    stack_length: float = Field(16.0, gt=0)
    stack_width: float = Field(12.0, gt=0)
    stack_mass: float = Field(0.3, ge=0)
    """Part of ``mass`` that sits in the stack: it lifts the centre of mass. With no stack
    (``stack_height`` 0) it stays in the chassis, so the robot weighs the same."""

    @field_validator("stack_mass")
    @classmethod
    def _part_of_the_mass(cls, stack_mass: float, info: ValidationInfo) -> float:
        mass = info.data.get("mass")
        if mass is not None and stack_mass >= mass:
            raise ValueError(f"must be less than body.mass ({mass:g} kg), of which it is a part")
        return stack_mass


class LegSettings(Schema):
    """One leg's geometry (all four are alike; right legs are mirrored)."""

    layout: Literal["sprawled"] = "sprawled"
    hip_x: float = Field(12.0, gt=0)
    """Hip axes sit at (+-hip_x, +-hip_y) from the body centre, at the chassis' mid height."""
    hip_y: float = Field(1.0, gt=0)
    """1 cm: the legs stand under the chassis, their feet 13.5 cm from the centre line,
    inside the bumper bars that ring the robot's footprint (``dogbot.robot``; with the
    bars on the chassis they stood 1.5 cm past them, and 9.5 put them 10 cm past, so a
    wall met a foot long before a bar; docs/twin.md, "Legs under the chassis")."""
    coxa: float = Field(3.5, ge=0)
    """Hip axis to shoulder axis (the shoulder servo's bracket), outwards."""
    femur: float = Field(6.0, gt=0)
    tibia: float = Field(11.0, gt=0)
    foot_radius: float = Field(1.0, gt=0)
    femur_rise: float = Field(30.0, ge=-45, le=60)
    """Femur above the horizontal at the stand pose (deg); raised, it brings the feet in."""
    tibia_tilt: float = Field(0.0, ge=-45, le=45)
    """Tibia from the vertical at the stand pose (deg, positive: foot outwards); 0 puts the foot under the knee."""
    splay: float = Field(0.0, ge=-60, le=60)
    """Leg direction from straight sideways at hip 125 (deg, positive: front legs forward, hind legs back)."""
    coxa_mass: float = Field(0.045, ge=0)
    """Bracket and shoulder servo."""
    femur_mass: float = Field(0.055, ge=0)
    """Femur and knee servo."""
    tibia_mass: float = Field(0.02, ge=0)


class ServoSettings(Schema):
    """Hobby servos: a stall torque, a no-load slew speed, and how units map to degrees."""

    deg_per_unit: float = Field(0.5, gt=0, le=1.5)
    """Horn degrees per position unit (4 us of pulse). Most servos turn 90-120 deg over 1-2 ms
    (0.36-0.48), some 180 (0.72, the paper's "0-180 degrees"); 0.5 sits between."""
    torque_nm: float = Field(0.6, gt=0)
    """Stall torque: 6.1 kg cm, a standard-size analogue servo at 6 V."""
    speed_rad_s: float = Field(5.24, gt=0)
    """No-load speed: 0.20 s per 60 deg. The setpoint slews no faster than this."""
    full_torque_deg: float = Field(4.0, gt=0)
    """Position error at which the servo gives its full torque (its proportional band)."""
    damping: float = Field(0.02, ge=0)
    """Joint damping, N m s/rad (motor back-EMF and gear losses)."""
    armature: float = Field(0.002, ge=0)
    """Reflected rotor inertia at the horn, kg m^2 (a small motor through a ~300:1 gear train)."""

    @property
    def kp(self) -> float:
        """Position gain, N m per rad of error."""
        return self.torque_nm / math.radians(self.full_torque_deg)


class NoiseSettings(Schema):
    """What differs from robot to robot (drawn once per episode from its seed)."""

    servo_offset_deg: float = Field(1.0, ge=0)
    """Standard deviation of each joint's calibration offset."""
    friction_sd: float = Field(0.1, ge=0, lt=1)
    """Relative standard deviation of each foot's friction."""


PAPER_FIT: dict[str, dict[str, object]] = {
    "hip_gain": {"LF": 1.16, "RF": 0.84, "LH": 1.16, "RH": 0.84},
    "offset_deg": {"LF": [-5.0, 0.0, 0.0], "RF": [5.0, 0.0, 0.0], "LH": [5.0, 0.0, 0.0], "RH": [-5.0, 0.0, 0.0]},
}
"""The ``twin.trim`` fitted to the drift of the paper's one measurement, FORW -0.12306 rad
per cycle (docs/twin.md; the twin's stride, 9.9 cm, falls short of the paper's 12): a
longer stride on the left (the drift to the right) and the front
legs turned counter-clockwise, the hind legs clockwise. The shipped gait comes from it."""


class TrimSettings(Schema):
    """A robot's fixed differences from the nominal design (not noise); none by default."""

    hip_gain: dict[str, float] = {}
    """Per leg (LF, RF, LH, RH): the hip servo's degrees per unit, relative to ``servo.deg_per_unit``."""
    offset_deg: dict[str, Annotated[list[float], Field(min_length=3, max_length=3)]] = {}
    """Per leg: hip, shoulder, knee zero offsets (deg, in the keyframes' sense: hip forward)."""

    @field_validator("hip_gain", "offset_deg")
    @classmethod
    def _known_legs(cls, mapping: dict[str, object]) -> dict[str, object]:
        unknown = sorted(set(mapping) - set(LEGS))
        if unknown:
            raise ValueError(f"unknown leg {unknown[0]!r} (expected {', '.join(LEGS)})")
        return mapping

    def gain(self, leg: str) -> float:
        return self.hip_gain.get(leg, 1.0)

    def offsets(self, leg: str) -> tuple[float, float, float]:
        hip, shoulder, knee = self.offset_deg.get(leg, (0.0, 0.0, 0.0))
        return hip, shoulder, knee


class TwinSettings(Schema):
    """The whole twin: ``ExperimentConfig.twin``."""

    body: BodySettings = BodySettings()
    leg: LegSettings = LegSettings()
    servo: ServoSettings = ServoSettings()
    friction: float = Field(0.8, gt=0)
    """Foot-floor sliding friction coefficient (rubber-tipped feet on a hard floor)."""
    noise: NoiseSettings = NoiseSettings()
    trim: TrimSettings = TrimSettings()
    timestep: float = Field(0.002, gt=0, le=0.005)
    """Physics step, s: ten per 20 ms servo frame."""

    @field_validator("timestep")
    @classmethod
    def _divides_the_frame(cls, timestep: float) -> float:
        # The walker runs a whole number of steps per frame: any other step would stretch or
        # shrink the boards' 20 ms frame, and with it every cycle's timing.
        steps = SERVO_FRAME_S / timestep
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"must divide the {SERVO_FRAME_S * 1000:g} ms servo frame into whole steps "
                             f"(e.g. 0.002 or 0.004), got {timestep:g}")
        return timestep
