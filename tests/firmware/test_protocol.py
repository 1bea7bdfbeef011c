"""The host-side helpers of the protocol module: words, status and control bytes, frames."""

from __future__ import annotations

import itertools

import pytest

from dogbot.hardware import protocol as p


def test_word_bits_follow_the_leg_order() -> None:
    assert p.encode_word({"LF": p.FORWARD_SWING}) == 0b00000001
    assert p.encode_word({"RF": p.BACKWARD_SWING}) == 0b00001000
    assert p.encode_word({"LH": p.FORWARD_SWING, "RH": p.BACKWARD_SWING}) == 0b10010000
    assert p.encode_word({}) == p.ALL_STOP == 0


def test_words_round_trip_and_code_3_reads_as_stop() -> None:
    for codes in itertools.product(p.PRIMITIVES, repeat=4):
        named = dict(zip(p.LEGS, codes))
        assert p.decode_word(p.encode_word(named)) == named
    assert p.decode_word(0xFF) == dict.fromkeys(p.LEGS, p.STOP)


@pytest.mark.parametrize("codes", [{"XX": 1}, {"LF": 3}, {"RH": -1}])
def test_encoding_refuses_unknown_legs_and_the_invalid_code(codes: dict[str, int]) -> None:
    with pytest.raises(ValueError):
        p.encode_word(codes)


def test_busy_undoes_the_pc_inversion() -> None:
    assert p.busy(0x00) and not p.busy(p.STATUS_BUSY)


def test_sensor_banks_round_trip_through_the_status_byte() -> None:
    for bank, names in enumerate(p.SENSOR_BANKS):
        for pattern in itertools.product((False, True), repeat=len(names)):
            touched = dict(zip(names, pattern))
            for running in (False, True):
                status = p.status_for(bank, touched, running)
                assert p.read_bank(bank, status) == touched
                assert p.busy(status) == running
    assert p.read_bank(0, 0xFF) == dict.fromkeys(("SL", "SR", "TS1", "TS2"), False)  # pull-ups: nothing touched
    assert set(p.SENSOR_BANKS[0]) | set(p.SENSOR_BANKS[1]) == {"SL", "SR", "TS1", "TS2", "TS3", "TS4"}


def test_control_byte_selects_bank_and_strobe_with_inversions() -> None:
    assert p.control_byte(bank=0, strobe=False) == p.CONTROL_INIT
    assert p.control_byte(bank=1, strobe=False) == p.CONTROL_INIT | p.CONTROL_SELECTIN
    assert p.control_byte(bank=0, strobe=True) == p.CONTROL_INIT | p.CONTROL_STROBE
    with pytest.raises(ValueError):
        p.control_byte(bank=2, strobe=False)


def test_frames_sum_to_zero_and_carry_their_length() -> None:
    write = p.frame(p.CMD_WRITE, 0xB7F0, b"\x01\x02")
    assert write[:4] == bytes([0x57, 0xB7, 0xF0, 2]) and sum(write) & 0xFF == 0
    read = p.frame(p.CMD_READ, 0xB600, 16)
    assert len(read) == 5 and sum(read) & 0xFF == 0
    for bad in (b"", bytes(17), 0, 17):
        with pytest.raises(ValueError):
            p.frame(p.CMD_WRITE, 0xB600, bad)


def test_pulse_mapping_mirrors_right_legs() -> None:
    assert p.pulse_cycles(0, right=False) == 2000 and p.pulse_cycles(0, right=True) == 4000
    assert p.pulse_cycles(125, right=True) == p.pulse_cycles(125, right=False) == 3000


def test_a_swing_runs_the_stroke_its_phase_bit_picks_and_toggles_the_bit() -> None:
    swings = {(p.FORWARD_SWING, p.AIR): p.AIR_FORWARD, (p.FORWARD_SWING, p.GROUND): p.GROUND_FORWARD,
              (p.BACKWARD_SWING, p.AIR): p.AIR_BACK, (p.BACKWARD_SWING, p.GROUND): p.GROUND_BACK}
    for leg in p.LEGS:
        for (code, phase), stroke in swings.items():
            assert p.stroke_of(code, phase) == stroke
            assert p.phase_after(code, phase, leg) == 1 - phase
        for code in (p.STOP, p.INVALID):
            for phase in (p.AIR, p.GROUND):
                assert p.stroke_of(code, phase) == p.STOP
                assert p.phase_after(code, phase, leg) == p.START_PHASE[leg]
    assert [p.STROKES[s] for s in swings.values()] == ["AIR_FORWARD", "GROUND_FORWARD", "AIR_BACK", "GROUND_BACK"]
    assert p.STROKES[p.STOP] == "STOP" and len(p.STROKES) == len(p.KEYFRAMES) == 5
    with pytest.raises(ValueError):
        p.stroke_of(p.FORWARD_SWING, 2)


def test_the_diagonal_lf_rh_starts_in_the_air() -> None:
    assert p.START_PHASE == {"LF": p.AIR, "RF": p.GROUND, "LH": p.GROUND, "RH": p.AIR}
    assert p.START_PHASES == (p.AIR, p.GROUND, p.GROUND, p.AIR)
    # The firmware's rule: start phase = bit 0 XOR bit 1 of the leg id.
    assert all(p.START_PHASE[leg] == (i ^ i >> 1) & 1 for i, leg in enumerate(p.LEGS))


def _airborne_frames(stroke: int) -> int:
    """Frames until an air stroke has set its foot down again (shoulder back at the stand pose)."""
    frames, lifted = 0, False
    for n, _, shoulder, _ in p.KEYFRAMES[stroke]:
        frames += n
        lifted = lifted or shoulder > p.STAND[1]
        if lifted and shoulder == p.STAND[1]:
            return frames
    raise AssertionError(f"{p.STROKES[stroke]} never sets its foot down")


def test_stroke_lengths_air_faster_than_ground() -> None:
    assert p.KEYFRAMES[p.STOP][-1][1:] == p.STAND  # STOP ends in the stand pose
    for air, ground in ((p.AIR_FORWARD, p.GROUND_BACK), (p.AIR_BACK, p.GROUND_FORWARD)):
        # A faster swing: shorter two-leg support. (An air stroke may go on pushing on the
        # floor with the other pair once its foot is down, the twin's trot does.)
        assert _airborne_frames(air) < p.stroke_frames(ground)
        assert p.stroke_frames(air) <= p.stroke_frames(ground)
