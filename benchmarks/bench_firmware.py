"""Emulator speed for the firmware tests: emulated vs wall time, and the frame interrupt's cost.

    python benchmarks/bench_firmware.py [--seconds S] [--quick]

Runs the shipped leg image for 10 emulated seconds (--quick: 1) with a swing every 0.5 s,
then flashes one fake board; prints the speed-ups over real time, the number of
instructions per second, and the latest point in a frame at which the OC1
interrupt finished (it must end before the shortest pulse, 1.2 ms).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import serial  # noqa: E402
from sizes import parse_sizes  # noqa: E402

from dogbot.flash.build import SHIPPED_DIR  # noqa: E402
from dogbot.flash.legs import flash_legs  # noqa: E402
from dogbot.hardware import protocol as p  # noqa: E402
from tests.firmware.frames import frames  # noqa: E402
from tests.firmware.hc11board import leg_board  # noqa: E402
from tests.flash.fakeboard import BootBoard  # noqa: E402
from tests.flash.protocol_fakehc11 import BOARDS  # noqa: E402


def legs(seconds: float) -> None:
    board = leg_board((SHIPPED_DIR / "legs.s19").read_bytes(), 1)
    steps = 0

    def count(_step: object) -> None:
        nonlocal steps
        steps += 1

    board.set_trace(count)
    start = time.perf_counter()
    for half in range(int(seconds * 2)):
        board.strobe(p.FORWARD_SWING if half % 2 else p.BACKWARD_SWING)
        board.run_for(0.5)
    wall = time.perf_counter() - start
    latest = max(c - f.start for f in frames(board) for c, _ in board.portb_writes if 0 <= c - f.start < p.FRAME_CYCLES)
    print(f"legs: {seconds:.0f} s emulated in {wall:.2f} s wall ({seconds / wall:.0f}x real time), "
          f"{steps} instructions ({steps / wall:,.0f}/s)")
    print(f"legs: OC1 interrupt done {latest} E cycles ({latest / 2000:.2f} ms) into the frame at the latest")


def flash() -> None:
    serial.protocol_handler_packages.append("tests.flash")
    BOARDS["bench"] = board = BootBoard()
    start = time.perf_counter()
    flash_legs("fakehc11://bench", "RF", 7812, sleep=lambda _: None, say=lambda _: None)
    wall = time.perf_counter() - start
    emulated = board.cycles / p.E_CLOCK_HZ
    print(f"flash: one board, {emulated:.1f} s emulated in {wall:.2f} s wall ({emulated / wall:.0f}x real time)")


if __name__ == "__main__":
    args = parse_sizes(__doc__, {"seconds": (10.0, 1.0, "emulated seconds of the leg image")})
    legs(args.seconds)
    flash()
