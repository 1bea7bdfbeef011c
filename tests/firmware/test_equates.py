"""The firmware's numbers are the protocol module's numbers, and its stroke tables legtables' tables."""

from __future__ import annotations

import re

import bincopy
import pytest

from dogbot.flash import keyframes
from dogbot.flash.build import FIRMWARE_DIR, SHIPPED_DIR
from dogbot.hardware import protocol as p
from dogbot.vocabulary import ACTIONS, IDLE, SENSORS

EQU = re.compile(r"^\s*\.equ\s+(\w+)\s*,\s*([^;\s]+)", re.MULTILINE)

SHARED = {
    "legs": ["STOP", "FORWARD_SWING", "BACKWARD_SWING", "INVALID", "FRAME_CYCLES", "HALF_FRAME_CYCLES",
             "WATCHDOG_FRAMES", "POSITION_MAX", "PULSE_MIN_CYCLES", "PIN_RUNNING", "PIN_COMMAND_MASK",
             "EEPROM_BASE", "LEG_ID_ADDRESS", "REGS"],
    "brain": ["ALL_STOP", "EEPROM_BASE", "REGS", "BRAIN_PIN_BUSY", "BRAIN_PIN_BUTTON", "BRAIN_PIN_LED",
              "BRAIN_SENSOR_MASK", "BRAIN_PIOC", "BRAIN_TICK_CYCLES", "BRAIN_RISE_TICKS", "BRAIN_BLINK_SHIFT",
              "BRAIN_BLINK_PHASES", "END_TIME", "END_DEAD", "END_BUTTON", "FAULT_NO_BUSY", "FAULT_BUSY_STUCK",
              "FAULT_COP", "FAULT_ILLEGAL", "FAULT_CLOCK", "ACTION_IDLE", "D_MAX_STEPS", "D_DEAD_REPEATS", "D_KIND",
              "D_GAITS", "GAIT_PHASES", "GAIT_RECORD", "D_PROGRAM", "TURNS", "TURNS_SIZE"],
    "talker": ["CMD_WRITE", "CMD_READ", "REPLY_BAD_FRAME", "MAX_BLOCK", "PROGRAM_CYCLES", "EEPROM_BASE",
               "CONFIG_ADDRESS", "REGS"],
}


def equates(name: str) -> dict[str, int]:
    text = (FIRMWARE_DIR / f"{name}.s").read_text()
    return {key: int(value, 0) for key, value in EQU.findall(text)}


@pytest.mark.parametrize("program", sorted(SHARED))
def test_every_shared_equate_matches_protocol(program: str) -> None:
    found = equates(program)
    missing = [key for key in SHARED[program] if key not in found]
    assert not missing, f"{program}.s lost its .equ for {missing}"
    wrong = {key: (found[key], getattr(p, key)) for key in SHARED[program] if found[key] != getattr(p, key)}
    assert not wrong


def test_pins_and_derived_values_match() -> None:
    legs = equates("legs")
    assert legs["JOINT_PIN_MASK"] == p.PIN_HIP | p.PIN_SHOULDER | p.PIN_KNEE
    assert legs["EEPROM_BASE"] + p.EEPROM_SIZE == equates("talker")["EEPROM_END"]
    assert p.PULSE_MAX_CYCLES == 4000 and p.FRAME_S == 0.020 and p.WATCHDOG_S == 1.0
    assert p.REPLY_WRITE == p.CMD_WRITE | 0x20 and p.REPLY_READ == p.CMD_READ | 0x20  # the talker's ORA #$20


def _stroke_at(image: bincopy.BinFile, address: int) -> tuple[tuple[int, ...], ...]:
    """The keyframes stored from ``address`` up to the 0-frame byte that ends a stroke."""
    keyframes = []
    while image[address] != 0:
        keyframes.append(tuple(image[address : address + 4]))
        address += 4
    return tuple(keyframes)


def test_the_committed_stroke_tables_are_generated_from_legtables() -> None:
    committed = (FIRMWARE_DIR / keyframes.INCLUDE).read_text()
    assert committed == keyframes.keyframes_inc(), "run: python -m dogbot.flash.build"
    assert '.include "keyframes.inc"' in (FIRMWARE_DIR / "legs.s").read_text()


def test_tables_in_the_image_are_the_protocol_tables(legs_symbols: dict[str, int]) -> None:
    image = bincopy.BinFile(str(SHIPPED_DIR / "legs.s19"))
    for stroke, expected in p.KEYFRAMES.items():
        assert _stroke_at(image, legs_symbols[keyframes.label(stroke)]) == expected, p.STROKES[stroke]
    # The (code, phase) -> stroke map: byte 2 * code + phase of `strokes`, a distance from itself.
    strokes = legs_symbols["strokes"]
    for code in (p.STOP, p.FORWARD_SWING, p.BACKWARD_SWING):
        for phase in (p.AIR, p.GROUND):
            entry = strokes + 2 * code + phase
            assert _stroke_at(image, entry + image[entry]) == p.KEYFRAMES[p.stroke_of(code, phase)], (code, phase)
    assert tuple(image[legs_symbols["stand"] : legs_symbols["stand"] + 3]) == p.STAND == p.KEYFRAMES[p.STOP][-1][1:]
    raw = image[legs_symbols["limits"] : legs_symbols["limits"] + 6]
    assert tuple((raw[i], raw[i + 1]) for i in range(0, 6, 2)) == p.JOINT_LIMITS
    assert legs_symbols["leg_id"] == p.LEG_ID_ADDRESS
    assert image[p.LEG_ID_ADDRESS] == p.LEG_ID_UNSET


@pytest.mark.parametrize("leg_id", range(len(p.LEGS)))
def test_the_firmware_starts_each_leg_at_its_start_phase(legs_s19: bytes, legs_symbols: dict[str, int],
                                                         leg_id: int) -> None:
    from dogbot.hardware.hc11board import leg_board

    board = leg_board(legs_s19, leg_id)
    board.run_for(0.05)
    start = p.START_PHASE[p.LEGS[leg_id]]
    assert board.read(legs_symbols["home"])[0] == board.read(legs_symbols["phase"])[0] == start


def test_tables_stay_inside_the_limits() -> None:
    for keyframes in p.KEYFRAMES.values():
        for _frames, *targets in keyframes:
            for joint, target in enumerate(targets):
                low, high = p.JOINT_LIMITS[joint]
                assert low <= target <= high


def test_brain_wiring_matches_the_vocabulary_and_the_leg_boards() -> None:
    brain = equates("brain")
    assert brain["BRAIN_SENSOR_MASK"] == (1 << len(SENSORS)) - 1  # PC0 = SENSORS[0] ... PC5 = SENSORS[5]
    assert p.BRAIN_ACTIONS == (*ACTIONS, IDLE) and p.BRAIN_ACTIONS[brain["ACTION_IDLE"]] == IDLE
    assert brain["BRAIN_TICK_CYCLES"] < p.COP_SHORTEST_CYCLES  # the tick can feed the COP in time
    assert brain["BRAIN_PIOC"] & 0x10 == 0  # HNDS = 0: simple strobed mode, STRB pulses on every PORTB write
    assert brain["TURNS"] + brain["TURNS_SIZE"] <= 0xC4  # below BUFFALO's RAM jump table
    assert set(p.BRAIN_REASONS) == {brain[k] for k in brain if k.startswith(("END_", "FAULT_"))}
