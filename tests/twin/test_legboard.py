"""The twin's leg boards run the firmware's strokes: the same table, interpolation, limits, mirroring, phase bit."""

from __future__ import annotations

import pytest

from dogbot import legtables as lt
from dogbot.twin.legboard import LegBoards
from tests.firmware.frames import primitive


def _play(boards: LegBoards, codes: tuple[int, ...]) -> list[list[tuple[int, ...]]]:
    """Every frame's left-frame positions of each leg while BUSY is up."""
    boards.take_up(codes)
    frames = []
    while boards.frame():
        frames.append([tuple(board.positions) for board in boards.boards])
    return frames


@pytest.mark.parametrize("behaviour", list(lt.PHASE_TABLE))
def test_cycles_run_the_firmware_frames(behaviour: str) -> None:
    """Two cycles from power-up: per phase and leg, the stroke legtables names and the
    positions the reference model of the firmware tests gives, frame by frame (shorter
    strokes hold their last position while the phase's longest one runs)."""
    boards = LegBoards()
    poses = [tuple(lt.STAND)] * len(lt.LEGS)
    for _ in range(2):
        for codes, strokes in zip(lt.PHASE_TABLE[behaviour], lt.cycle_strokes(behaviour)):
            frames = _play(boards, codes)
            assert len(frames) == max(lt.stroke_frames(s) for s in strokes)
            for leg, stroke in enumerate(strokes):
                expected = primitive(poses[leg], lt.KEYFRAMES[stroke])
                expected += [expected[-1]] * (len(frames) - len(expected))
                assert [frame[leg] for frame in frames] == expected
                poses[leg] = expected[-1]


def test_right_legs_get_mirrored_pulses_and_stop_resets_the_phase() -> None:
    boards = LegBoards()
    boards.take_up((lt.FORWARD_SWING,) * 4)
    assert [b.stroke for b in boards.boards] == [lt.AIR_FORWARD, lt.GROUND_FORWARD, lt.GROUND_FORWARD, lt.AIR_FORWARD]
    while boards.frame():
        pass
    pulses = boards.pulses()
    for leg, board in enumerate(boards.boards):
        mirrored = tuple(lt.POSITION_MAX - p for p in board.positions) if leg % 2 else tuple(board.positions)
        assert tuple(pulses[leg]) == mirrored
    assert [b.phase for b in boards.boards] != [lt.START_PHASE[leg] for leg in lt.LEGS]
    boards.take_up((lt.INVALID, lt.STOP, lt.STOP, lt.INVALID))  # code 3 acts as STOP
    assert [b.stroke for b in boards.boards] == [lt.STOP] * 4
    assert [b.phase for b in boards.boards] == [lt.START_PHASE[leg] for leg in lt.LEGS]


def test_joint_limits_clamp_every_frame() -> None:
    """A table that asks beyond JOINT_LIMITS is clamped, as the firmware clamps it."""
    from dogbot.twin.legboard import Tables

    wild = dict(lt.KEYFRAMES)
    wild[lt.AIR_FORWARD] = ((4, 250, 0, 250),)
    boards = LegBoards(Tables(keyframes=wild))
    frames = _play(boards, (lt.FORWARD_SWING, lt.STOP, lt.STOP, lt.STOP))
    (hip_low, hip_high), (sh_low, sh_high), (knee_low, knee_high) = lt.JOINT_LIMITS
    assert frames[-1][0] == (hip_high, sh_low, knee_high)
    assert all(hip_low <= f[0][0] <= hip_high and sh_low <= f[0][1] <= sh_high for f in frames)
