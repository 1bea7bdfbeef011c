"""The host arbitrator's gait tables: each behaviour as a short list of command words.

One program step on the robot is one gait cycle: the behaviour's phases sent
in order, each phase one data word (two bits per leg, see ``protocol``), each
strobed and run until BUSY clears. The tables are data, kept here and only
here; ``firmware/PROTOCOL.md`` ("Behaviour gait tables") draws the same table.

Design of the tables (F = FORWARD_SWING, B = BACKWARD_SWING, S = STOP):

* FORW is a trot: the diagonal pairs LF+RH and RF+LH alternate, one pair
  swinging forward while the other pushes back.
* BACK is FORW reversed: the same two walking phases in the opposite order.
* LEFT and RIGHT turn on the spot: the two sides swing in opposition (the
  right side pushes back while the left swings forward turns the robot left).
* Every cycle ends with an all-STOP phase that plants the feet in the standing
  pose, so any behaviour can follow any other, and a cycle is the same unit as
  one simulator step (which also ends "with the legs planted").

The first word of every behaviour differs from the others' first words and
from all-STOP, so a receiver that sees a cycle from its start (the virtual
robot) knows which behaviour it is.
"""

from __future__ import annotations

from typing import Final

from dogbot.hardware.protocol import (
    ALL_STOP,
    BACKWARD_SWING,
    FORWARD_SWING,
    FRAME_S,
    LEGS,
    STOP,
    decode_word,
    encode_word,
    primitive_frames,
)
from dogbot.legtables import PHASE_TABLE
from dogbot.vocabulary import ACTIONS, IDLE

def _words(phases: tuple[tuple[int, ...], ...]) -> tuple[int, ...]:
    return tuple(encode_word(dict(zip(LEGS, codes))) for codes in phases)


GAITS: Final[dict[str, tuple[int, ...]]] = {name: _words(phases) for name, phases in PHASE_TABLE.items()}
"""Per behaviour (and IDLE): the data words of one cycle, in the order they are strobed."""


def phase_seconds(word: int) -> float:
    """How long BUSY stays up after ``word`` is strobed: its longest leg primitive."""
    return max(primitive_frames(code) for code in decode_word(word).values()) * FRAME_S


def cycle_seconds(behaviour: str) -> float:
    """Nominal duration of one gait cycle of ``behaviour`` on the real robot."""
    return sum(phase_seconds(word) for word in GAITS[behaviour])


def behaviour_starting_with(word: int) -> str | None:
    """The behaviour whose cycle begins with ``word`` (IDLE for all-STOP), or None."""
    for name, words in GAITS.items():
        if words[0] == word:
            return name
    return None


def _check_tables() -> None:
    """The properties the virtual robot and the docs rely on; checked at import."""
    assert set(GAITS) == set(ACTIONS) | {IDLE}
    assert GAITS[IDLE] == (ALL_STOP,)
    firsts = [words[0] for words in GAITS.values()]
    assert len(set(firsts)) == len(firsts), "gait cycles must start with distinct words"
    for name in ACTIONS:
        assert GAITS[name][-1] == ALL_STOP, f"{name} must end planted (all STOP)"


_check_tables()


def gait_table_markdown() -> str:
    """The gait tables as the markdown table of ``firmware/PROTOCOL.md`` (a test keeps them equal)."""
    letter = {FORWARD_SWING: "F", BACKWARD_SWING: "B", STOP: "S"}
    rows = ["| behaviour | phase | " + " | ".join(LEGS) + " | word | BUSY |", "|---|---|" + "---|" * len(LEGS) + "---|---|"]
    for name, phases in PHASE_TABLE.items():
        for index, (codes, word) in enumerate(zip(phases, GAITS[name]), 1):
            legs = " | ".join(letter[c] for c in codes)
            rows.append(f"| {name} | {index} | {legs} | 0x{word:02X} | {phase_seconds(word) * 1000:.0f} ms |")
    return "\n".join(rows)
