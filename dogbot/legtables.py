"""The leg boards' motion tables: the primitives' keyframes and the numbers they rest on.

These are facts about the robot's legs, not about the link, so they sit below
every layer: the firmware runs them (``firmware/legs.s`` repeats them as
``.equ`` lines and tables; ``tests/firmware/test_equates.py`` checks the two),
the host's arbitrators (``dogbot.hardware.gaits``) sequence them, and the
MuJoCo twin plays them frame by frame. ``dogbot.hardware.protocol`` re-exports
every name here; never retype a number.
"""

from __future__ import annotations

from typing import Final

from dogbot.vocabulary import IDLE

# --------------------------------------------------------------------------
# Legs and primitive codes (the data word)
# --------------------------------------------------------------------------

LEGS: Final = ("LF", "RF", "LH", "RH")
"""Leg names in data-word order: leg i owns data bits 2i+1:2i. The index is also
the leg-id byte the firmware reads from EEPROM (odd id = right side = mirrored)."""

STOP: Final = 0
FORWARD_SWING: Final = 1
BACKWARD_SWING: Final = 2
INVALID: Final = 3
"""Code 3 is never sent; a board that latches it runs STOP."""

PRIMITIVES: Final = {STOP: "STOP", FORWARD_SWING: "FORWARD_SWING", BACKWARD_SWING: "BACKWARD_SWING"}


# --------------------------------------------------------------------------
# The leg boards' frame (MC68HC11E9, 8 MHz crystal)
# --------------------------------------------------------------------------

E_CLOCK_HZ: Final = 2_000_000
FRAME_CYCLES: Final = 40_000
FRAME_S: Final = FRAME_CYCLES / E_CLOCK_HZ  # 20 ms

# --------------------------------------------------------------------------
# Joints and keyframes
# --------------------------------------------------------------------------

# Joint positions are bytes: unit 0 = 1.0 ms pulse, 250 = 2.0 ms. Degrees per unit depend on the
# servo (most swing 90-120 deg over 1-2 ms): calibrate each joint before reading units as angles.
POSITION_MAX: Final = 250

JOINT_LIMITS: Final = ((60, 190), (90, 180), (80, 200))
"""Safe (low, high) position per joint, hip/shoulder/knee, in a left leg's frame.
A right leg mirrors positions (p -> 250 - p), so its limits mirror too."""

STAND: Final = (125, 110, 125)
"""Pose at power-up and the target of STOP: hip centred, foot on the ground."""

KEYFRAMES: Final = {
    STOP: ((10, 125, 110, 125),),
    FORWARD_SWING: ((4, 80, 160, 170), (6, 170, 160, 170), (4, 170, 110, 125)),
    BACKWARD_SWING: ((14, 80, 110, 125),),
}
"""Per primitive: keyframes (frames, hip, shoulder, knee) in a left leg's frame.
A primitive interpolates linearly from wherever the joints are to each target;
frame k of an n-frame keyframe sits at start + (target - start) * k // n
(the division truncates toward the start). FORWARD_SWING lifts the foot, carries
it forward and sets it down; BACKWARD_SWING pushes it back on the ground."""


def primitive_frames(code: int) -> int:
    """How many frames a primitive runs (PB0 high) — the BUSY time of one phase."""
    return sum(frames for frames, *_ in KEYFRAMES[STOP if code == INVALID else code])


# --------------------------------------------------------------------------
# Behaviours: each a cycle of phases, one primitive code per leg per phase
# --------------------------------------------------------------------------
# The host's arbitrators (dogbot.hardware.gaits, which turns these into data
# words and explains the design) and the brain board sequence these phases.

F, B, S = FORWARD_SWING, BACKWARD_SWING, STOP

PHASE_TABLE: Final[dict[str, tuple[tuple[int, int, int, int], ...]]] = {
    #          LF RF LH RH
    "FORW": ((F, B, B, F), (B, F, F, B), (S, S, S, S)),
    "BACK": ((B, F, F, B), (F, B, B, F), (S, S, S, S)),
    "LEFT": ((F, B, F, B), (B, F, B, F), (S, S, S, S)),
    "RIGHT": ((B, F, B, F), (F, B, F, B), (S, S, S, S)),
    IDLE: ((S, S, S, S),),
}
"""Per behaviour (and IDLE): its phases, each a code per leg in ``LEGS`` order."""
