"""The host arbitrator's gait tables: each behaviour as two command words, and the resync.

One program step on the robot is one gait cycle: the behaviour's phases sent
in order, each phase one data word (two bits per leg, see ``protocol``), each
strobed and run until BUSY clears. The tables are data, kept in
``dogbot.legtables.PHASE_TABLE``; ``firmware/PROTOCOL.md`` ("Behaviour gait
tables") draws the same table.

Every leg board keeps a phase bit (``legtables``): a swing command runs an air
or a ground stroke depending on it, then toggles it; STOP puts it back at the
leg's start phase. A cycle is played from the start phases and leaves every
bit there again, so the stroke a leg runs in each phase is fixed
(``CYCLES``). Design (F = FORWARD_SWING, B = BACKWARD_SWING, S = STOP):

* FORW is a trot: the diagonal pairs LF+RH and RF+LH alternate, one pair in
  the air carrying its feet forward while the other pushes back on the ground.
* BACK is the same trot with every stroke reversed: the stance pair pushes
  forward. (With only a backward ground stroke, the paper's BACK walked forwards.)
* LEFT and RIGHT turn on the spot with the same diagonal pairs, the stance legs
  of the two sides pushing in opposite directions (lifting a whole side, as the
  paper did, tips the robot towards it).
* No cycle ends in an all-STOP phase (planting the feet scrubs them); IDLE is
  two all-STOP phases.

The phase bit's hazard: a missed or extra strobe leaves one leg out of step
until its next STOP. So before a cycle of a behaviour other than the previous
cycle's, the host (and the brain) strobe one all-STOP phase, ``RESYNC``; after
an IDLE cycle or a reset the bits are at their start phase already. A lone
all-STOP phase is never an IDLE cycle, so a receiver that sees a cycle from its
start (the virtual robot) can tell what the legs did.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

from dogbot.hardware.protocol import (
    AIR_BACK,
    AIR_FORWARD,
    ALL_STOP,
    BACKWARD_SWING,
    FORWARD_SWING,
    FRAME_S,
    GROUND_BACK,
    GROUND_FORWARD,
    LEGS,
    START_PHASES,
    STOP,
    STROKES,
    encode_word,
    run_phase,
    stroke_frames,
)
from dogbot.legtables import PHASE_TABLE, cycle_strokes, needs_resync  # noqa: F401 (re-exported)
from dogbot.vocabulary import ACTIONS, IDLE


@dataclass(frozen=True)
class Phase:
    """One strobed word of a cycle and the stroke it makes each leg (``LEGS`` order) run."""

    word: int
    strokes: tuple[int, ...]

    @property
    def seconds(self) -> float:
        """How long BUSY stays up after the strobe: the phase's longest stroke."""
        return max(stroke_frames(stroke) for stroke in self.strokes) * FRAME_S


def _phases(name: str) -> tuple[Phase, ...]:
    words = (encode_word(dict(zip(LEGS, codes))) for codes in PHASE_TABLE[name])
    return tuple(Phase(word, strokes) for word, strokes in zip(words, cycle_strokes(name)))


CYCLES: Final[dict[str, tuple[Phase, ...]]] = {name: _phases(name) for name in PHASE_TABLE}
"""Per behaviour (and IDLE): the phases of one cycle, in the order they are strobed."""

GAITS: Final[dict[str, tuple[int, ...]]] = {name: tuple(p.word for p in phases) for name, phases in CYCLES.items()}
"""Per behaviour (and IDLE): the data words of one cycle."""

RESYNC: Final = Phase(ALL_STOP, (STOP,) * len(LEGS))
"""The all-STOP phase strobed before a change of behaviour: every leg back at its start phase."""


def cycle_seconds(behaviour: str) -> float:
    """Nominal duration of one gait cycle of ``behaviour`` on the real robot (without a resync)."""
    return sum(phase.seconds for phase in CYCLES[behaviour])


def behaviour_starting_with(strokes: tuple[int, ...]) -> str | None:
    """The behaviour whose cycle begins with the legs running ``strokes`` (IDLE for all STOP), or None."""
    for name, phases in CYCLES.items():
        if phases[0].strokes == strokes:
            return name
    return None


def _check_tables() -> None:
    """The properties the virtual robot, the brain and the docs rely on; checked at import."""
    assert set(CYCLES) == set(ACTIONS) | {IDLE}
    assert CYCLES[IDLE] == (RESYNC, RESYNC), "IDLE is two all-STOP phases"
    firsts = [phases[0].strokes for phases in CYCLES.values()]
    assert len(set(firsts)) == len(firsts), "gait cycles must start with distinct strokes"
    for name in ACTIONS:
        assert RESYNC.strokes not in {p.strokes for p in CYCLES[name]}, f"{name} must not stop all legs"
        phases = START_PHASES
        for codes in PHASE_TABLE[name]:
            _, phases = run_phase(codes, phases)
        assert phases == START_PHASES, f"{name} must leave every leg at its start phase"


_check_tables()


STROKE_LETTERS: Final = {STOP: "S", AIR_FORWARD: "AF", GROUND_FORWARD: "GF", AIR_BACK: "AB", GROUND_BACK: "GB"}
"""Short names of the strokes in the docs' gait table (``STROKES`` gives the long ones)."""
assert set(STROKE_LETTERS) == set(range(len(STROKES)))


def gait_table_markdown() -> str:
    """The gait tables as the markdown table of ``firmware/PROTOCOL.md`` (a test keeps them equal)."""
    letter = {FORWARD_SWING: "F", BACKWARD_SWING: "B", STOP: "S"}
    rows = ["| behaviour | phase | " + " | ".join(LEGS) + " | word | BUSY |", "|---|---|" + "---|" * len(LEGS) + "---|---|"]
    named = [(name, index, codes, phase) for name in PHASE_TABLE
             for index, (codes, phase) in enumerate(zip(PHASE_TABLE[name], CYCLES[name]), 1)]
    named.append(("resync", "-", (STOP,) * len(LEGS), RESYNC))
    for name, index, codes, phase in named:
        legs = " | ".join(f"{letter[c]} {STROKE_LETTERS[s]}" for c, s in zip(codes, phase.strokes))
        rows.append(f"| {name} | {index} | {legs} | 0x{phase.word:02X} | {phase.seconds * 1000:.0f} ms |")
    return "\n".join(rows)
