"""The gait tables: the properties the arbitrator, the virtual robot and the docs rely on."""

from __future__ import annotations

import pytest

from dogbot.config import RobotConfig
from dogbot.hardware import protocol
from dogbot.hardware.gaits import (
    CYCLES,
    GAITS,
    RESYNC,
    PHASE_TABLE,
    behaviour_starting_with,
    cycle_seconds,
    needs_resync,
)
from dogbot.vocabulary import ACTIONS, IDLE

F, B, S = protocol.FORWARD_SWING, protocol.BACKWARD_SWING, protocol.STOP
AF, GF, AB, GB = protocol.AIR_FORWARD, protocol.GROUND_FORWARD, protocol.AIR_BACK, protocol.GROUND_BACK
AIR_STROKES, GROUND_STROKES = {AF, AB}, {GF, GB}
DIAGONALS = ({"LF", "RH"}, {"RF", "LH"})


def test_words_carry_each_legs_code_in_its_bits() -> None:
    # FORW phase 1 by hand: LF=F (bits 1:0), RF=B (3:2), LH=B (5:4), RH=F (7:6).
    assert GAITS["FORW"][0] == 0b01_10_10_01
    for name, phases in PHASE_TABLE.items():
        for codes, word in zip(phases, GAITS[name]):
            assert tuple(protocol.decode_word(word)[leg] for leg in protocol.LEGS) == codes


def test_what_each_leg_runs_follows_from_its_phase_bit() -> None:
    # By hand, from LF and RH starting in the air: a swing is an air stroke in the air
    # phase and a ground stroke in the ground phase, and toggles the phase.
    assert [p.strokes for p in CYCLES["FORW"]] == [(AF, GB, GB, AF), (GB, AF, AF, GB)]
    assert [p.strokes for p in CYCLES["BACK"]] == [(AB, GF, GF, AB), (GF, AB, AB, GF)]
    assert [p.strokes for p in CYCLES["LEFT"]] == [(AB, GB, GF, AF), (GF, AF, AB, GB)]
    assert [p.strokes for p in CYCLES["RIGHT"]] == [(AF, GF, GB, AB), (GB, AB, AF, GF)]
    assert [p.strokes for p in CYCLES[IDLE]] == [(S,) * 4, (S,) * 4] == [RESYNC.strokes] * 2


def _ground(name: str) -> dict[str, set[int]]:
    """The ground strokes each leg makes in a cycle of ``name``."""
    found: dict[str, set[int]] = {leg: set() for leg in protocol.LEGS}
    for phase in CYCLES[name]:
        for leg, stroke in zip(protocol.LEGS, phase.strokes):
            if stroke in GROUND_STROKES:
                found[leg].add(stroke)
    return found


def test_every_walking_phase_swings_one_diagonal_pair_and_stands_on_the_other() -> None:
    for name in ACTIONS:
        for phase in CYCLES[name]:
            air = {leg for leg, stroke in zip(protocol.LEGS, phase.strokes) if stroke in AIR_STROKES}
            ground = {leg for leg, stroke in zip(protocol.LEGS, phase.strokes) if stroke in GROUND_STROKES}
            assert air in DIAGONALS and ground == set(protocol.LEGS) - air, (name, phase)
        assert all(len(strokes) == 1 for strokes in _ground(name).values())  # each leg stands once a cycle


def test_the_stance_legs_push_the_way_the_behaviour_is_named() -> None:
    assert set().union(*_ground("FORW").values()) == {GB}  # feet pushed back: the body goes forward
    assert set().union(*_ground("BACK").values()) == {GF}  # the paper's tables had no such stroke
    left, right = _ground("LEFT"), _ground("RIGHT")
    for leg in protocol.LEGS:
        right_side = leg.startswith("R")
        assert left[leg] == ({GB} if right_side else {GF})  # right side forward, left side back: CCW
        assert right[leg] == ({GF} if right_side else {GB})


def test_no_behaviour_holds_still_or_sends_an_invalid_code() -> None:
    for name in ACTIONS:
        assert all(word != protocol.ALL_STOP for word in GAITS[name])
        assert protocol.INVALID not in {c for codes in PHASE_TABLE[name] for c in codes}


def test_first_strokes_identify_the_behaviour() -> None:
    for name, phases in CYCLES.items():
        assert behaviour_starting_with(phases[0].strokes) == name
    assert behaviour_starting_with((AF, AF, AF, AF)) is None
    # The words alone do not: FORW's second word is BACK's first.
    assert GAITS["FORW"][1] == GAITS["BACK"][0]


def test_a_resync_precedes_only_a_change_between_walking_behaviours() -> None:
    assert RESYNC.word == protocol.ALL_STOP
    for behaviour in (*ACTIONS, IDLE):
        assert not needs_resync(None, behaviour)  # after a reset the bits are at their start phase
        assert not needs_resync(IDLE, behaviour)  # as after an IDLE cycle
        assert not needs_resync(behaviour, behaviour)
        assert not needs_resync(behaviour, IDLE)  # IDLE stops every leg itself
    for before in ACTIONS:
        for after in ACTIONS:
            assert needs_resync(before, after) == (before != after)


def test_timing_matches_the_keyframes_and_the_simulated_cycle() -> None:
    frames = {stroke: sum(k[0] for k in protocol.KEYFRAMES[stroke]) for stroke in protocol.KEYFRAMES}
    for phases in CYCLES.values():
        for phase in phases:
            assert phase.seconds == pytest.approx(max(frames[s] for s in phase.strokes) * protocol.FRAME_S)
    assert RESYNC.seconds == pytest.approx(frames[S] * protocol.FRAME_S)
    # One robot cycle lasts about as long as one simulated cycle (within 10 %).
    simulated = RobotConfig().cycle_seconds
    for name in ACTIONS:
        assert abs(cycle_seconds(name) - simulated) < 0.1 * simulated


def test_protocol_md_draws_the_same_table() -> None:
    from pathlib import Path

    from dogbot.hardware.gaits import gait_table_markdown

    doc = (Path(__file__).resolve().parents[2] / "firmware" / "PROTOCOL.md").read_text(encoding="utf-8")
    section = doc[doc.index("## Behaviour gait tables") :]
    section = section.split("\n## ", 1)[0]  # up to the next section, if any
    table = [line for line in section.splitlines() if line.startswith("|")]
    assert "\n".join(table) == gait_table_markdown()
