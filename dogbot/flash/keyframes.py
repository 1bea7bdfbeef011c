"""``firmware/keyframes.inc``: the leg firmware's stroke tables, generated from ``dogbot.legtables``.

The keyframe numbers are decided in Python (the MuJoCo twin tunes them), so
``legs.s`` does not spell them out: it includes this file. Changing a number is
one command, ``python -m dogbot.flash.build``, which writes this include and
rebuilds the shipped images; ``tests/firmware/test_equates.py`` fails while the
committed include, or the images, lag behind the tables.

Layout (all in the EEPROM, read by ``legs.s``'s ``begin``):

* ``strokes``: one byte per (code, phase bit), at index 2 * code + bit for the
  codes STOP, FORWARD_SWING and BACKWARD_SWING: the distance from that byte to
  the first keyframe of the stroke ``legtables.stroke_of`` names (so
  ``abx; ldab 0,x; abx`` reaches it);
* each stroke's keyframes, four bytes each (frames, hip, shoulder, knee), and a
  0 frames byte that ends it. A stroke whose keyframes end another's is stored
  once, inside the longer one;
* ``stand``: the STOP stroke's last target, the pose of power-up.
"""

from __future__ import annotations

import sys
from pathlib import Path

from dogbot.atomic import write_text
from dogbot.legtables import AIR, BACKWARD_SWING, FORWARD_SWING, GROUND, KEYFRAMES, STOP, STROKES, stroke_of
from dogbot.resources import shipped

INCLUDE = "keyframes.inc"
CODES = (STOP, FORWARD_SWING, BACKWARD_SWING)
"""The codes a board takes up (code 3 is mapped to STOP before the lookup)."""


def map_index(code: int, phase: int) -> int:
    """The byte of ``strokes`` a leg reads for ``code`` taken up at ``phase``."""
    return 2 * code + phase


def label(stroke: int) -> str:
    return f"stroke_{STROKES[stroke].lower()}"


def _stored(strokes: list[int]) -> dict[int, tuple[int, int]]:
    """Per stroke: (the stroke whose bytes hold it, its keyframe index there); suffixes share."""
    longest_first = sorted(strokes, key=lambda s: -len(KEYFRAMES[s]))
    home: dict[int, tuple[int, int]] = {}
    for stroke in longest_first:
        frames = KEYFRAMES[stroke]
        for host in longest_first:
            if home.get(host) == (host, 0) and KEYFRAMES[host][len(KEYFRAMES[host]) - len(frames):] == frames:
                home[stroke] = (host, len(KEYFRAMES[host]) - len(frames))
                break
        else:
            home[stroke] = (stroke, 0)
    return home


def keyframes_inc() -> str:
    """The text of ``firmware/keyframes.inc`` for the current ``legtables``."""
    strokes = sorted(KEYFRAMES)
    home = _stored(strokes)
    lines = [
        "; keyframes.inc -- GENERATED from dogbot/legtables.py by `python -m dogbot.flash.build`: do not edit.",
        "; The leg firmware's stroke tables (left-leg frame); layout in dogbot/flash/keyframes.py.",
        "strokes:                        ; by 2 * code + phase bit: distance to the stroke's first keyframe",
    ]
    for code in CODES:
        for phase in (AIR, GROUND):
            stroke = stroke_of(code, phase)
            index = map_index(code, phase)
            distance = f"{label(stroke)}-strokes-{index}"
            lines.append(f"        .byte   {distance:<34}; code {code}, phase {phase}: {STROKES[stroke]}")
    stop_host, stop_start = home[STOP]
    stand_at = (stop_host, stop_start + len(KEYFRAMES[STOP]) - 1)
    for stroke in strokes:
        if home[stroke] != (stroke, 0):
            continue  # stored inside a longer stroke
        for index, (frames, *targets) in enumerate(KEYFRAMES[stroke]):
            lines += [f"{label(other)}:" for other in strokes if home[other] == (stroke, index)]
            if (stroke, index) == stand_at:
                lines.append(f"        .byte   {frames}")
                lines.append("stand:")
                lines.append(f"        .byte   {', '.join(map(str, targets))}")
            else:
                lines.append(f"        .byte   {frames}, {', '.join(map(str, targets))}")
        lines.append("        .byte   0")
    return "\n".join(lines) + "\n"


def write_include(firmware_dir: Path | None = None) -> Path:
    """Write the include beside ``legs.s`` (the checkout's ``firmware/``)."""
    path = (firmware_dir or shipped("firmware")) / INCLUDE
    write_text(path, keyframes_inc())
    return path


if __name__ == "__main__":
    print(f"wrote {write_include(Path(sys.argv[1]) if len(sys.argv) > 1 else None)}")
