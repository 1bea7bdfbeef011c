"""The robot's wiring and protocol as constants: the one place host and firmware agree on.

``firmware/PROTOCOL.md`` is the prose version of this module; ``firmware/legs.s``
repeats the numbers as ``.equ`` lines, and ``tests/firmware/test_equates.py``
fails when the two drift apart. Import from here; never retype a number.

Three layers:

* the PC parallel port (data word, status and control bits with the
  inversions the PC hardware applies, the two sensor banks);
* the leg boards (MC68HC11E9 at 2 MHz E clock: pins, frame, pulse widths,
  joint limits, the phase bit and the strokes' keyframe tables, the watchdog);
* the flashing path (EEPROM map, bootstrap baud rates, talker frames).
"""

from __future__ import annotations

from typing import Final

from dogbot.legtables import (  # the leg boards' motion tables live below every layer: the twin reads them too
    AIR,
    AIR_BACK,
    AIR_FORWARD,
    BACKWARD_SWING,
    E_CLOCK_HZ,
    FORWARD_SWING,
    FRAME_CYCLES,
    FRAME_S,
    GROUND,
    GROUND_BACK,
    GROUND_FORWARD,
    INVALID,
    JOINT_LIMITS,
    KEYFRAMES,
    LEGS,
    POSITION_MAX,
    PRIMITIVES,
    STAND,
    START_PHASE,
    START_PHASES,
    STOP,
    STROKE_OF,
    STROKES,
    phase_after,
    run_phase,
    stroke_frames,
    stroke_of,
)

# --------------------------------------------------------------------------
# Legs and primitive codes (the data word)
# --------------------------------------------------------------------------

CODE_BITS: Final = 2
CODE_MASK: Final = 0b11
ALL_STOP: Final = 0x00
"""The word the host writes and strobes on every exit path."""


def leg_shift(leg: str) -> int:
    """Bit position of ``leg``'s two-bit code in the data word."""
    return LEGS.index(leg) * CODE_BITS


def encode_word(codes: dict[str, int]) -> int:
    """Pack per-leg codes into one data word; legs not named get STOP.

    Raises ValueError for an unknown leg or a code that is not 0, 1 or 2,
    so the host never sends the invalid code on purpose.
    """
    word = 0
    for leg, code in codes.items():
        if leg not in LEGS:
            raise ValueError(f"unknown leg {leg!r}; expected one of {', '.join(LEGS)}")
        if code not in PRIMITIVES:
            raise ValueError(f"leg {leg}: code {code} is not STOP, FORWARD_SWING or BACKWARD_SWING")
        word |= code << leg_shift(leg)
    return word


def decode_word(word: int) -> dict[str, int]:
    """Per-leg codes as a board sees them (code 3 already mapped to STOP)."""
    codes = {}
    for leg in LEGS:
        code = (word >> leg_shift(leg)) & CODE_MASK
        codes[leg] = STOP if code == INVALID else code
    return codes


# --------------------------------------------------------------------------
# PC parallel port: status register (read with PPRSTATUS)
# --------------------------------------------------------------------------
# Register bit = pin level, except BUSY, which the PC inverts.

STATUS_ERROR: Final = 0x08  # nERROR pin 15
STATUS_SELECT: Final = 0x10  # SELECT pin 13
STATUS_PAPEROUT: Final = 0x20  # PAPEROUT pin 12
STATUS_ACK: Final = 0x40  # nACK pin 10
STATUS_BUSY: Final = 0x80  # BUSY pin 11, inverted by the PC: bit reads 0 while the pin is high
STATUS_BUSY_INVERTED: Final = True

BUSY_ACTIVE_HIGH: Final = True
"""The BUSY pin is high while any leg runs a primitive (an OR gate over the PB0 outputs;
a dead board does not show behind it: see firmware/README.md)."""

BUSY_RISE_S: Final = 2 * 0.020
"""BUSY does not rise at the strobe but at the boards' next frame start (up to one
frame plus ~0.5 ms later). After a strobe the host first waits up to this long
for BUSY to rise (a board that never raises it is not responding), then for it
to fall; polling for "not busy" straight after the strobe would race the boards."""

SENSOR_ACTIVE_LOW: Final = True
"""A touched sensor closes a switch to ground: its line reads low (status bit 0)."""

SENSOR_BANKS: Final = (
    {"SL": STATUS_ERROR, "SR": STATUS_SELECT, "TS1": STATUS_PAPEROUT, "TS2": STATUS_ACK},
    {"TS3": STATUS_ERROR, "TS4": STATUS_SELECT},
)
"""Sensor name -> status bit, per bank. Bank 1 leaves PAPEROUT and nACK unused."""


def _pin_high(status: int, bit: int, inverted: bool) -> bool:
    """The level of a status pin, from its register bit and whether the PC inverts it."""
    return bool(status & bit) != inverted


def _status_bit(bit: int, pin_high: bool, inverted: bool) -> int:
    """The register bit a PC reads for a pin at that level (the inverse of ``_pin_high``)."""
    return bit if pin_high != inverted else 0


def busy(status: int) -> bool:
    """True while a leg still runs its primitive (undoing the PC's BUSY inversion)."""
    return _pin_high(status, STATUS_BUSY, STATUS_BUSY_INVERTED) == BUSY_ACTIVE_HIGH


def read_bank(bank: int, status: int) -> dict[str, bool]:
    """Touched (True) or free for each sensor of ``bank`` in a status byte."""
    return {name: _pin_high(status, bit, False) != SENSOR_ACTIVE_LOW for name, bit in SENSOR_BANKS[bank].items()}


def status_for(bank: int, touched: dict[str, bool], busy_line: bool) -> int:
    """The status byte a PC would read: the inverse of ``read_bank`` and ``busy``.

    Used by the virtual robot; unused status bits read 1 (pull-ups).
    """
    used = STATUS_BUSY
    status = _status_bit(STATUS_BUSY, busy_line == BUSY_ACTIVE_HIGH, STATUS_BUSY_INVERTED)
    for name, bit in SENSOR_BANKS[bank].items():
        used |= bit
        status |= _status_bit(bit, touched.get(name, False) != SENSOR_ACTIVE_LOW, False)
    return (status | (0xFF & ~used)) & 0xF8  # bits 2..0 are not status lines


# --------------------------------------------------------------------------
# PC parallel port: control register (written with PPWCONTROL)
# --------------------------------------------------------------------------
# The PC inverts STROBE, AUTOFD and SELECTIN: writing 1 drives the pin low.

CONTROL_STROBE: Final = 0x01  # nSTROBE pin 1, inverted: bit 1 = pin low = strobe active
CONTROL_AUTOFD: Final = 0x02  # nAUTOFD pin 14, inverted, unused (keep 0)
CONTROL_INIT: Final = 0x04  # nINIT pin 16, not inverted, unused (keep 1: pin high)
CONTROL_SELECTIN: Final = 0x08  # nSELECTIN pin 17, inverted: bit 0 = pin high = bank 0, bit 1 = pin low = bank 1
CONTROL_INVERTED: Final = CONTROL_STROBE | CONTROL_AUTOFD | CONTROL_SELECTIN

SELECT_SETTLE_S: Final = 30e-6
"""Wait after switching sensor banks (nSELECTIN) before reading the status: the
multiplexer's outputs drive the cable's capacitance against the pull-ups, so a
read a microsecond later can still see the old bank. 20-50 us covers a few
metres of cable; it costs 60 us per sensor read against a 0.8 s gait cycle."""

STROBE_PULSE_S: Final = 5e-6
"""Minimum nSTROBE low time; the boards latch on the falling edge (STRA, EGA=0)
and need two E cycles (1 us); 5 us leaves margin for the parallel board's buffer."""


def control_byte(*, bank: int, strobe: bool) -> int:
    """The control register value for a sensor bank with the strobe asserted or not."""
    if bank not in (0, 1):
        raise ValueError(f"sensor bank {bank} does not exist (0 or 1)")
    value = CONTROL_INIT
    if bank:
        value |= CONTROL_SELECTIN
    if strobe:
        value |= CONTROL_STROBE
    return value


# --------------------------------------------------------------------------
# Leg board: MC68HC11E9, 8 MHz crystal
# --------------------------------------------------------------------------

REGS: Final = 0x1000
"""On-chip register block (INIT reset value)."""

PIN_HIP: Final = 0x40  # PA6 / OC2
PIN_SHOULDER: Final = 0x20  # PA5 / OC3
PIN_KNEE: Final = 0x10  # PA4 / OC4
JOINT_PINS: Final = (PIN_HIP, PIN_SHOULDER, PIN_KNEE)
JOINTS: Final = ("hip", "shoulder", "knee")
PIN_RUNNING: Final = 0x01  # PB0, high while a primitive runs
PIN_COMMAND_MASK: Final = 0x03  # PC1:PC0, latched into PORTCL on the STRA falling edge

HALF_FRAME_CYCLES: Final = FRAME_CYCLES // 2
"""OC5 ticks at half frame so the COP is served every 10 ms, inside the shortest COP period."""

WATCHDOG_FRAMES: Final = 50
WATCHDOG_S: Final = WATCHDOG_FRAMES * FRAME_S  # 1 s without a strobe -> STOP

COP_SHORTEST_CYCLES: Final = 1 << 15
"""Shortest COP time-out (CR1:CR0 = 00): 2^15 E cycles = 16.4 ms at 2 MHz."""

PULSE_MIN_CYCLES: Final = 2_000  # 1.0 ms
CYCLES_PER_UNIT: Final = 8  # 4 us of pulse per unit
PULSE_MAX_CYCLES: Final = PULSE_MIN_CYCLES + CYCLES_PER_UNIT * POSITION_MAX  # 2.0 ms


def pulse_cycles(position: int, *, right: bool) -> int:
    """The pulse width in E cycles the firmware emits for a left-frame position."""
    physical = POSITION_MAX - position if right else position
    return PULSE_MIN_CYCLES + CYCLES_PER_UNIT * physical


# --------------------------------------------------------------------------
# Flashing: EEPROM, bootstrap mode, talker frames
# --------------------------------------------------------------------------

EEPROM_BASE: Final = 0xB600
EEPROM_SIZE: Final = 512
LEG_ID_ADDRESS: Final = 0xB602
"""The leg-id byte (an index into LEGS); the shipped image holds LEG_ID_UNSET and
the loader patches it. A board with any other value than 0..3 drives no servo."""
LEG_ID_UNSET: Final = 0xFF
CONFIG_ADDRESS: Final = 0x103F
CONFIG_NOCOP: Final = 0x04
"""CONFIG bit that disables the COP when 1 (erased); flash-legs clears it."""

BOOT_BAUDS: Final = (7812, 1200)
"""E9 bootstrap ROM speeds with an 8 MHz crystal (E/256 and the 1200 fallback)."""
BOOT_SYNC: Final = 0xFF
BOOT_RAM_SIZE: Final = 512
BOOT_IDLE_CHARS: Final = 4
"""The ROM ends a download shorter than 512 bytes after RxD idles ~4 characters."""

TALKER_HELLO: Final = b"TK1"
"""What the talker sends once it runs from RAM."""
CMD_WRITE: Final = 0x57  # 'W': erase, program and read back a block
CMD_READ: Final = 0x52  # 'R': read a block
REPLY_WRITE: Final = 0x77  # 'w'
REPLY_READ: Final = 0x72  # 'r'
REPLY_BAD_FRAME: Final = 0x3F  # '?': checksum or address refused
MAX_BLOCK: Final = 16
"""Data bytes per frame; frames are cmd, addr hi, addr lo, len, data..., checksum."""
PROGRAM_CYCLES: Final = 20_000
"""10 ms erase and 10 ms program time per byte (tEEPROM at 2 MHz)."""


def checksum(data: bytes) -> int:
    """The byte that makes a frame sum to zero modulo 256."""
    return -sum(data) & 0xFF


def frame(cmd: int, address: int, payload: bytes | int) -> bytes:
    """A talker frame. ``payload`` is the data (write) or a byte count (read)."""
    if isinstance(payload, int):
        length, data = payload, b""
    else:
        length, data = len(payload), payload
    if not 1 <= length <= MAX_BLOCK:
        raise ValueError(f"block of {length} bytes; frames carry 1..{MAX_BLOCK}")
    head = bytes([cmd, address >> 8 & 0xFF, address & 0xFF, length]) + data
    return head + bytes([checksum(head)])


# --------------------------------------------------------------------------
# Brain board: a fifth MC68HC11E9 running the program (firmware/brain.s)
# --------------------------------------------------------------------------
# PORTB carries the command word (same bits as the parallel port's data lines);
# STRB pulses on every PORTB write and goes to the four STRA inputs.

BRAIN_PIN_BUSY: Final = 0x01  # PA0 input: the OR of the four PB0 lines
BRAIN_PIN_BUTTON: Final = 0x02  # PA1 input: start button to ground, pull-up (pressed = 0)
BRAIN_PIN_LED: Final = 0x40  # PA6 output: on while running, blinks the end reason after
BRAIN_SENSOR_MASK: Final = 0x3F  # PC5..PC0 = SENSORS reversed: PC0 = SL ... PC5 = TS4, touched = 0
BRAIN_PIOC: Final = 0x01
"""PIOC: simple strobed mode (HNDS = 0) with INVB = 1, so STRB is an active-high pulse
of two E cycles after each PORTB write; its falling edge, with the word already
stable, is the edge the legs latch on (their STRA, EGA = 0)."""
BRAIN_TICK_CYCLES: Final = HALF_FRAME_CYCLES
"""The brain's OC1 tick (10 ms): times the BUSY waits and drives the LED."""
BRAIN_TICK_S: Final = BRAIN_TICK_CYCLES / E_CLOCK_HZ
BRAIN_RISE_TICKS: Final = round(BUSY_RISE_S / BRAIN_TICK_S) + 1
"""BUSY must rise within BUSY_RISE_S of a strobe; +1 tick because the first tick comes early."""
BRAIN_BLINK_SHIFT: Final = 4
BRAIN_BLINK_PHASES: Final = 32
"""The LED's code: phases of 2**BRAIN_BLINK_SHIFT ticks (160 ms); in each run of
BRAIN_BLINK_PHASES phases the LED is on in the even phases below 2 * reason."""

END_TIME: Final = 1
END_DEAD: Final = 2
END_BUTTON: Final = 3
FAULT_NO_BUSY: Final = 4
FAULT_BUSY_STUCK: Final = 5
FAULT_COP: Final = 6
FAULT_ILLEGAL: Final = 7
FAULT_CLOCK: Final = 8
BRAIN_REASONS: Final = {
    END_TIME: "time",
    END_DEAD: "dead",
    END_BUTTON: "button",
    FAULT_NO_BUSY: "BUSY never rose",
    FAULT_BUSY_STUCK: "BUSY stuck high",
    FAULT_COP: "COP reset",
    FAULT_ILLEGAL: "illegal opcode",
    FAULT_CLOCK: "clock monitor",
}
"""The brain's end and fault codes (the LED blinks the number); time and dead are the runner's stop reasons."""

BRAIN_ACTIONS: Final = ("FORW", "BACK", "LEFT", "RIGHT", "STOP")
"""Action codes 0..4 in the brain: vocabulary.ACTIONS, then IDLE."""
ACTION_IDLE: Final = 4

# The data dogbot appends to the firmware at its `data` label:
D_MAX_STEPS: Final = 0  # word
D_DEAD_REPEATS: Final = 2  # word
D_KIND: Final = 4  # 0 strict table, 1 compiled loose code
D_GAITS: Final = 5  # one record per BRAIN_ACTIONS entry
GAIT_PHASES: Final = 2  # every behaviour's cycle (and IDLE's) has two phases
GAIT_RECORD: Final = 2 * GAIT_PHASES  # (word, fall timeout in ticks) per phase
D_PROGRAM: Final = D_GAITS + GAIT_RECORD * len(BRAIN_ACTIONS)
TURNS: Final = 0x40
"""RAM of the loose program's deviate-action visit counts, one byte each ..."""
TURNS_SIZE: Final = 0x84
"""... up to BUFFALO's RAM jump table at $00C4."""
