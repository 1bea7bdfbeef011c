"""The shipped leg firmware, executed: PWM, strokes and the phase bit, strobe, PB0, watchdog, mirroring, limits."""

from __future__ import annotations

import pytest

from dogbot.flash.keyframes import label
from dogbot.hardware import protocol as p
from dogbot.legtables import PHASE_TABLE, cycle_strokes
from dogbot.hardware.hc11board import (
    VECTOR_CLOCK,
    VECTOR_COP,
    Board,
    PinConflict,
    leg_board,
)

from .frames import Frame, first_after, frames, primitive, widths

FRAME = p.FRAME_CYCLES
RIGHT_IDS = (1, 3)
LEG_IDS = range(len(p.LEGS))


def first_stroke(leg_id: int, code: int) -> int:
    """The stroke a freshly reset leg runs for ``code``: picked by its start phase."""
    return p.stroke_of(code, p.START_PHASE[p.LEGS[leg_id]])


def outlast(leg_id: int, code: int) -> float:
    """Seconds that see that stroke through and a few frames more (whatever the keyframe numbers)."""
    return (p.stroke_frames(first_stroke(leg_id, code)) + 5) * p.FRAME_S


def strobed(s19: bytes, leg_id: int, code: int, *, phase: float = 0.5, after: float = 0.6) -> tuple[Board, int]:
    """Boot a board, let it idle 5 frames, strobe ``code`` at ``phase`` of a frame, run on."""
    board = leg_board(s19, leg_id)
    board.run_until(5 * FRAME + round(phase * FRAME))
    when = board.cycles
    board.strobe(code)
    board.run_for(after)
    return board, when


def test_idle_board_holds_stand_pose_with_20ms_frames(legs_s19: bytes) -> None:
    board = leg_board(legs_s19, 0)
    board.run_for(0.3)
    seen = frames(board)
    assert len(seen) >= 14
    for before, after in zip(seen, seen[1:]):
        assert abs(after.start - before.start - FRAME) <= FRAME // 100
    assert {f.widths for f in seen} == {widths(p.STAND, right=False)}
    assert {f.running for f in seen} == {0}


@pytest.mark.parametrize("leg_id", LEG_IDS)
@pytest.mark.parametrize("code", [p.FORWARD_SWING, p.BACKWARD_SWING, p.STOP])
def test_a_stroke_follows_its_keyframes_and_pb0_runs_exactly_with_it(legs_s19: bytes, leg_id: int, code: int) -> None:
    board, when = strobed(legs_s19, leg_id, code, after=outlast(leg_id, code))
    seen = frames(board)
    first = first_after(seen, when)
    assert seen[first].start - when < FRAME  # starts on the very next frame
    expected = primitive(p.STAND, p.KEYFRAMES[first_stroke(leg_id, code)])
    right = leg_id in RIGHT_IDS
    got = seen[first : first + len(expected)]
    assert [f.widths for f in got] == [widths(pose, right=right) for pose in expected]
    assert [f.running for f in seen[first - 3 : first + len(expected) + 3]] == [0] * 3 + [1] * len(expected) + [0] * 3
    held = {f.widths for f in seen[first + len(expected) :]}
    assert held == {widths(expected[-1], right=right)}
    assert_sane(seen, right=right)


def assert_sane(seen: list[Frame], *, right: bool) -> None:
    """Every frame 20 ms (1 %) after the last, every pulse inside its joint's limits."""
    for before, after in zip(seen, seen[1:]):
        assert abs(after.start - before.start - FRAME) <= FRAME // 100
    for frame in seen:
        for joint, width in enumerate(frame.widths):
            ends = sorted(p.pulse_cycles(limit, right=right) for limit in p.JOINT_LIMITS[joint])
            assert ends[0] <= width <= ends[1]


@pytest.mark.parametrize("phase", [0.1, 0.5, 0.97])
def test_strobe_anywhere_in_a_frame_starts_the_next_frame(legs_s19: bytes, phase: float) -> None:
    board, when = strobed(legs_s19, 0, p.FORWARD_SWING, phase=phase, after=0.1)
    seen = frames(board)
    first = first_after(seen, when)
    assert seen[first].running == 1 and seen[first - 1].running == 0
    assert seen[first].widths != seen[first - 1].widths


@pytest.mark.parametrize(("left_id", "right_id"), [(0, 3), (2, 1)])  # pairs with the same start phase
def test_right_leg_mirrors_every_joint(legs_s19: bytes, left_id: int, right_id: int) -> None:
    left, _ = strobed(legs_s19, left_id, p.FORWARD_SWING)
    right, _ = strobed(legs_s19, right_id, p.FORWARD_SWING)
    total = 2 * p.PULSE_MIN_CYCLES + p.CYCLES_PER_UNIT * p.POSITION_MAX
    pairs = list(zip(frames(left), frames(right)))
    assert len(pairs) > 30
    assert any(l.widths != r.widths for l, r in pairs)
    for l, r in pairs:
        assert tuple(total - w for w in l.widths) == r.widths


def test_invalid_code_acts_as_stop(legs_s19: bytes) -> None:
    board, _ = strobed(legs_s19, 0, p.FORWARD_SWING, after=outlast(0, p.FORWARD_SWING))
    swung = primitive(p.STAND, p.KEYFRAMES[first_stroke(0, p.FORWARD_SWING)])[-1]
    when = board.cycles
    board.strobe(p.INVALID)
    board.run_for(outlast(0, p.STOP))
    seen = frames(board)
    first = first_after(seen, when)
    expected = primitive(swung, p.KEYFRAMES[p.STOP])
    assert [f.widths for f in seen[first : first + len(expected)]] == [widths(q, right=False) for q in expected]
    assert seen[-1].widths == widths(p.STAND, right=False)


def test_watchdog_stops_a_walking_leg_after_one_second(legs_s19: bytes) -> None:
    board, when = strobed(legs_s19, 0, p.BACKWARD_SWING, after=2.5)
    seen = frames(board)
    first = first_after(seen, when)
    runs = [i for i in range(1, len(seen)) if seen[i].running and not seen[i - 1].running]
    assert runs[0] == first
    assert len(runs) == 2, "exactly one watchdog STOP, and no STOP after STOP"
    stop_at = seen[runs[1]].start
    assert p.WATCHDOG_S <= (stop_at - when) / p.E_CLOCK_HZ <= p.WATCHDOG_S + 2 * p.FRAME_S
    assert runs[1] - first == p.WATCHDOG_FRAMES
    back = primitive(p.STAND, p.KEYFRAMES[first_stroke(0, p.BACKWARD_SWING)])[-1]
    expected = primitive(back, p.KEYFRAMES[p.STOP])
    assert [f.widths for f in seen[runs[1] : runs[1] + len(expected)]] == [widths(q, right=False) for q in expected]


def test_strobes_keep_the_watchdog_quiet(legs_s19: bytes) -> None:
    board, _ = strobed(legs_s19, 0, p.FORWARD_SWING, after=outlast(0, p.FORWARD_SWING))
    board.strobe(p.BACKWARD_SWING)
    board.run_for(0.7)
    seen = frames(board)
    starts = [i for i in range(1, len(seen)) if seen[i].running and not seen[i - 1].running]
    assert len(starts) == 2  # the two strobes, no watchdog STOP in 1.4 s


def test_unset_leg_id_drives_no_servo_and_still_feeds_the_cop(legs_s19: bytes) -> None:
    board = leg_board(legs_s19, None)  # the shipped image: LEG_ID_UNSET
    assert board.read(p.LEG_ID_ADDRESS)[0] == p.LEG_ID_UNSET
    board.run_for(0.1)
    board.strobe(p.FORWARD_SWING)
    board.run_for(0.3)  # CopReset would raise
    assert board.edges == []
    assert board.pb0_at(board.cycles) == 0


@pytest.mark.parametrize("leg_id", [0, 1])
def test_joint_limits_hold_whatever_the_tables_say(legs_s19: bytes, legs_symbols: dict[str, int], leg_id: int) -> None:
    board = leg_board(legs_s19, leg_id)
    stroke = first_stroke(leg_id, p.FORWARD_SWING)
    wild = (250, 0, 250)
    board.write(legs_symbols[label(stroke)] + 1, bytes(wild))  # first keyframe, out of every limit
    board.run_until(5 * FRAME)
    when = board.cycles
    board.strobe(p.FORWARD_SWING)
    board.run_for(outlast(leg_id, p.FORWARD_SWING))
    first_frames = p.KEYFRAMES[stroke][0][0]
    table = ((first_frames, *wild),) + p.KEYFRAMES[stroke][1:]
    expected = primitive(p.STAND, table)
    assert expected[first_frames - 1] == tuple(hi if w else lo for w, (lo, hi) in zip(wild, p.JOINT_LIMITS))
    seen = frames(board)
    got = [f.widths for f in seen]
    first = first_after(seen, when)
    right = leg_id in RIGHT_IDS
    assert got[first : first + len(expected)] == [widths(q, right=right) for q in expected]
    assert_sane(seen, right=right)


def test_a_cop_reset_restarts_the_leg_through_its_pseudo_vector(legs_s19: bytes, legs_symbols: dict[str, int]) -> None:
    board = leg_board(legs_s19, 0)
    board.run_for(0.1)
    board.write(legs_symbols["cop"], 0x39)  # RTS: the COP routine does nothing
    board.run_for(0.03)
    assert [r.kind for r in board.resets][:1] == ["cop"]
    assert board.resets[0].target == 0x00FA and board.read(0x00FA, 3) == bytes([0x7E, 0xB6, 0x03])  # JMP reset
    board.write(legs_symbols["cop"], 0x86)  # the routine repaired: the restarted leg runs on
    board.resets.clear()
    board.run_for(0.2)
    board.strobe(p.FORWARD_SWING)
    board.run_for(0.4)
    assert board.resets == []
    assert any(f.running for f in frames(board)[-20:])


@pytest.mark.parametrize("vector", [VECTOR_COP, VECTOR_CLOCK])
def test_every_reset_slot_leads_back_to_the_stand_pose(legs_s19: bytes, vector: int) -> None:
    board, _ = strobed(legs_s19, 1, p.FORWARD_SWING, after=0.15)
    board.reset_through(vector)
    board.run_for(0.3)
    assert board.resets[-1].target == {VECTOR_COP: 0x00FA, VECTOR_CLOCK: 0x00FD}[vector]
    assert frames(board)[-1].widths == widths(p.STAND, right=True)


def test_an_illegal_opcode_traps_into_a_clean_restart(legs_s19: bytes, legs_symbols: dict[str, int]) -> None:
    board = leg_board(legs_s19, 2)
    board.run_for(0.05)
    board.write(legs_symbols["main"], 0x41)  # an opcode the HC11 does not have
    board.run_for(0.01)
    assert board.resets and board.resets[0].kind == "illegal" and board.resets[0].target == 0x00F7
    board.write(legs_symbols["main"], 0x3E)  # WAI again
    board.run_for(0.2)
    assert frames(board)[-1].widths == widths(p.STAND, right=False)


def test_driving_the_command_pins_as_outputs_is_caught(legs_s19: bytes, legs_symbols: dict[str, int]) -> None:
    board = leg_board(legs_s19, 0)
    # "clr DDRC,x" becomes "com DDRC,x": PC1:0 would fight the parallel board's drivers
    address = next(a for a in range(p.EEPROM_BASE, p.EEPROM_BASE + 0x60) if board.read(a, 2) == bytes([0x6F, 0x07]))
    board.write(address, 0x63)
    with pytest.raises(PinConflict, match="drives PC pins"):
        board.run_for(0.01)


def test_frame_work_ends_before_the_shortest_pulse(legs_s19: bytes) -> None:
    board, _ = strobed(legs_s19, 3, p.FORWARD_SWING, after=0.4)
    latest = max(c - f.start for f in frames(board) for c, _ in board.portb_writes if 0 <= c - f.start < FRAME)
    shortest = min(min(f.widths) for f in frames(board))
    assert latest < shortest


# ---- the phase bit: every (code, phase) runs its stroke, as dogbot.legtables says ------------

WATCHDOG, COP = "watchdog", "cop"


def play(s19: bytes, leg_id: int, events: list[int | str]) -> list[int]:
    """Strobe codes one after another (each once the last stroke is over), or let the watchdog
    trip, or reset the board through the COP; check every stroke frame by frame against the model
    (``stroke_of``/``phase_after`` from the start phase, ``primitive`` for the frames). Returns
    the strokes the model expected, so a test can also say which."""
    leg, right = p.LEGS[leg_id], leg_id in RIGHT_IDS
    board = leg_board(s19, leg_id)
    board.run_until(5 * FRAME + FRAME // 2)
    phase, pose, code_last = p.START_PHASE[leg], p.STAND, p.STOP
    checks, strokes = [], []
    for event in events:
        when = board.cycles
        if event == COP:
            board.reset_through(VECTOR_COP)
            board.run_for(0.1)
            phase, pose, code_last = p.START_PHASE[leg], p.STAND, p.STOP  # a restart stands at once
            checks.append((board.cycles, [p.STAND] * 3, False))
            board.run_for(0.1)
            continue
        if event == WATCHDOG:
            assert code_last != p.STOP, "the watchdog trips only a walking leg"
            stroke, phase, code_last = p.STOP, p.START_PHASE[leg], p.STOP
            board.run_for(p.WATCHDOG_S + 0.3)
            trip = True
        else:
            stroke = p.stroke_of(event, phase)
            phase = p.phase_after(event, phase, leg)
            code_last = p.STOP if event == p.INVALID else event
            board.strobe(event)
            board.run_for((p.stroke_frames(stroke) + 3) * p.FRAME_S)
            trip = False
        expected = primitive(pose, p.KEYFRAMES[stroke])
        pose = expected[-1]
        strokes.append(stroke)
        checks.append((when, expected, trip))
    seen = frames(board)
    for when, expected, trip in checks:
        first = first_after(seen, when)
        if trip:  # the watchdog's STOP starts where PB0 rises again
            first = next(i for i in range(first, len(seen)) if seen[i].running and not seen[i - 1].running)
        got = [f.widths for f in seen[first : first + len(expected)]]
        assert got == [widths(q, right=right) for q in expected]
    if COP not in events:  # a restart begins a new frame train
        assert_sane(seen, right=right)
    return strokes


@pytest.mark.parametrize("leg_id", LEG_IDS)
@pytest.mark.parametrize("code", [p.FORWARD_SWING, p.BACKWARD_SWING])
def test_a_swing_toggles_the_phase_bit(legs_s19: bytes, leg_id: int, code: int) -> None:
    start = p.START_PHASE[p.LEGS[leg_id]]
    strokes = play(legs_s19, leg_id, [code, code, code])
    assert strokes == [p.stroke_of(code, start), p.stroke_of(code, 1 - start), p.stroke_of(code, start)]
    assert strokes[0] != strokes[1]  # one is the air stroke, the other the ground stroke


@pytest.mark.parametrize("leg_id", LEG_IDS)
@pytest.mark.parametrize("restore", [p.STOP, p.INVALID, WATCHDOG, COP])
def test_stop_invalid_watchdog_and_reset_put_the_bit_back_at_the_start_phase(
        legs_s19: bytes, leg_id: int, restore: int | str) -> None:
    strokes = play(legs_s19, leg_id, [p.FORWARD_SWING, restore, p.FORWARD_SWING])
    assert strokes[0] == strokes[-1] == first_stroke(leg_id, p.FORWARD_SWING)  # not the other phase's stroke


@pytest.mark.parametrize("leg_id", LEG_IDS)
def test_each_leg_plays_its_column_of_every_cycle(legs_s19: bytes, leg_id: int) -> None:
    """A leg's codes of every behaviour, cycle after cycle, with the resync between behaviours."""
    events: list[int | str] = []
    expected: list[int] = []
    for name in ("FORW", "LEFT", "BACK", "RIGHT"):
        column = [codes[leg_id] for codes in PHASE_TABLE[name]]
        events += [p.STOP] + column * 2
        expected += [p.STOP] + [strokes[leg_id] for strokes in cycle_strokes(name)] * 2
    assert play(legs_s19, leg_id, events) == expected
