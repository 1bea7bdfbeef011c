"""The leg boards' motion tables: the strokes' keyframes, the phase bit and the numbers they rest on.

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

# --------------------------------------------------------------------------
# The step phase: one bit per leg board
# --------------------------------------------------------------------------
# Every ground stroke of the paper's primitives pushed the foot backwards, so
# no phase table could walk the robot backwards or turn it in place (issue 17).
# Each leg board therefore keeps a phase bit: the same swing command is an air
# stroke or a ground stroke depending on it, and the bit toggles whenever a
# swing starts. STOP (and code 3, the watchdog and every reset) puts the bit
# back at the leg's start phase: the diagonal LF+RH starts in the air.

AIR: Final = 0
GROUND: Final = 1
START_PHASE: Final = {"LF": AIR, "RF": GROUND, "LH": GROUND, "RH": AIR}
"""The phase bit after STOP, per leg. The firmware derives it from the leg id
(bit 0 XOR bit 1: LF 0 and RH 3 start in the air)."""

STROKES: Final = ("STOP", "AIR_FORWARD", "GROUND_FORWARD", "AIR_BACK", "GROUND_BACK")
"""Stroke names; a stroke's id is its index. Stroke 0 is what STOP (and code 3) runs."""
AIR_FORWARD: Final = 1
"""Lift the foot, carry it forward, set it down."""
GROUND_FORWARD: Final = 2
"""Push the foot forward along the floor: the body moves back."""
AIR_BACK: Final = 3
"""Lift the foot, carry it backward, set it down."""
GROUND_BACK: Final = 4
"""Push the foot back along the floor: the body moves forward."""

STROKE_OF: Final = {
    (FORWARD_SWING, AIR): AIR_FORWARD,
    (FORWARD_SWING, GROUND): GROUND_FORWARD,
    (BACKWARD_SWING, AIR): AIR_BACK,
    (BACKWARD_SWING, GROUND): GROUND_BACK,
}
"""The stroke a swing command runs, by (code, phase bit when it is taken up)."""


def stroke_of(code: int, phase: int) -> int:
    """The stroke a leg runs when it takes up ``code`` with its bit at ``phase``."""
    if phase not in (AIR, GROUND):
        raise ValueError(f"phase {phase} is neither AIR ({AIR}) nor GROUND ({GROUND})")
    return STROKE_OF.get((code, phase), STOP)


def phase_after(code: int, phase: int, leg: str) -> int:
    """A leg's phase bit once it has taken up ``code``: a swing toggles it, anything else resets it."""
    if (code, phase) in STROKE_OF:
        return GROUND if phase == AIR else AIR
    return START_PHASE[leg]


def run_phase(codes: tuple[int, ...], phases: tuple[int, ...]) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """What the four legs (``LEGS`` order) run for one phase's codes from their bits, and their bits after."""
    strokes = tuple(stroke_of(code, phase) for code, phase in zip(codes, phases))
    after = tuple(phase_after(code, phase, leg) for code, phase, leg in zip(codes, phases, LEGS))
    return strokes, after


START_PHASES: Final = tuple(START_PHASE[leg] for leg in LEGS)
"""The four legs' bits after an all-STOP, in ``LEGS`` order."""


KEYFRAMES: Final = {
    # Tuned in the MuJoCo twin (docs/twin.md, `dogbot twin gaits`): a trot whose
    # feet are on the floor more than half the time. An air stroke lifts the
    # foot (shoulder up, knee folded in) while the hip starts forward, carries
    # it to the front of the stride, drops it in one frame (9 frames in all),
    # then pushes it back on the floor with the other pair; a ground stroke
    # pushes for the whole 19-frame phase at the same speed (about 3 units a
    # frame), so the body never stops and no foot scrubs. A phase lasts 19
    # frames, a cycle 0.76 s (the simulator's cycle is 0.8 s). The carry stays
    # within a 0.20 s/60 deg servo's reach at up to 0.72 deg per unit.
    # The back strokes mirror the forward ones in the hip (h -> 250 - h).
    STOP: ((10, 125, 110, 125),),
    AIR_FORWARD: ((3, 110, 160, 190), (5, 168, 160, 190), (1, 168, 110, 125), (10, 138, 110, 125)),
    GROUND_FORWARD: ((19, 168, 110, 125),),
    AIR_BACK: ((3, 140, 160, 190), (5, 82, 160, 190), (1, 82, 110, 125), (10, 112, 110, 125)),
    GROUND_BACK: ((19, 82, 110, 125),),
}
"""Per stroke id: keyframes (frames, hip, shoulder, knee) in a left leg's frame.
A stroke interpolates linearly from wherever the joints are to each target;
frame k of an n-frame keyframe sits at start + (target - start) * k // n
(the division truncates toward the start), every joint clamped to
``JOINT_LIMITS`` every frame. A right leg mirrors every position (p -> 250 - p).
``firmware/keyframes.inc`` is generated from this table
(``python -m dogbot.flash.keyframes``)."""


def stroke_frames(stroke: int) -> int:
    """How many frames a stroke runs (PB0 high): its share of a phase's BUSY time."""
    return sum(frames for frames, *_ in KEYFRAMES[stroke])


# --------------------------------------------------------------------------
# Behaviours: each a cycle of phases, one primitive code per leg per phase
# --------------------------------------------------------------------------
# The host's arbitrators (dogbot.hardware.gaits, which turns these into data
# words and explains the design) and the brain board sequence these phases.

F, B, S = FORWARD_SWING, BACKWARD_SWING, STOP

PHASE_TABLE: Final[dict[str, tuple[tuple[int, int, int, int], ...]]] = {
    #          LF RF LH RH
    "FORW": ((F, B, B, F), (B, F, F, B)),  # diagonal trot, the stance legs push back
    "BACK": ((B, F, F, B), (F, B, B, F)),  # the stance legs push forward
    "LEFT": ((B, B, F, F), (F, F, B, B)),  # right-side stance legs push back, left-side forward: CCW
    "RIGHT": ((F, F, B, B), (B, B, F, F)),
    IDLE: ((S, S, S, S), (S, S, S, S)),
}
"""Per behaviour (and IDLE): its two phases, each a code per leg in ``LEGS`` order,
played from every leg's start phase; after a whole cycle every bit is back there.
IDLE is two all-STOP phases, so that a lone all-STOP phase (the resync the host
and the brain strobe before a change of behaviour) differs from an IDLE cycle."""


def cycle_strokes(behaviour: str) -> tuple[tuple[int, ...], ...]:
    """The strokes each phase of ``behaviour``'s cycle runs, per leg, from the start phases."""
    phases, played = START_PHASES, []
    for codes in PHASE_TABLE[behaviour]:
        strokes, phases = run_phase(codes, phases)
        played.append(strokes)
    return tuple(played)
