"""Opening the robot named by ``--port``: a ppdev device, or ``sim`` for the virtual robot."""

from __future__ import annotations

import math
import os
import stat
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from dogbot.atomic import check_target
from dogbot.episode.body import Referee
from dogbot.errors import OutputError
from dogbot.hardware.link import Link, WallClock
from dogbot.hardware.robot_body import HardwareBody
from dogbot.hardware.virtual_board import SimClock, VirtualBoard
from dogbot.sim.simulator import MazeSim
from dogbot.words import either

SIM_PORT = "sim"


@dataclass
class Robot:
    """An open robot: its body for the episode runner and, if simulated, the
    virtual board, whose simulation referees the episode."""

    body: HardwareBody
    name: str
    board: VirtualBoard | None = None

    @property
    def referee(self) -> Referee | None:
        return self.board


@contextmanager
def open_robot(
    port: str,
    make_sim: Callable[[], MazeSim],
    *,
    sim_speed: float = 1.0,
    trace: str | Path | None = None,
    also: Sequence[str] = (),
) -> Iterator[Robot]:
    """The robot on ``port``, released (and its trace closed) however the block ends.

    ``make_sim`` builds the virtual robot's simulated body (``--port sim`` only);
    ``sim_speed`` is how much faster than real time the virtual robot runs (0:
    no waiting at all); ``trace`` is a file the virtual board appends each
    latched word to, as it happens (a live log, so not written atomically);
    ``also``: the other ports the caller takes (``brain-sim``), named when a port is not there.
    """
    trace_file = _open_trace(trace) if trace else None
    try:
        if port == SIM_PORT:
            broken: list[OutputError] = []

            def record(t: float, word: int) -> None:
                # Never raises: it runs inside the board's latch, the halt's STOP included, where
                # an exception would escape the body's halt. A failure is reported at the end.
                assert trace_file is not None
                if broken:
                    return
                try:
                    trace_file.write(f"{t:.4f} 0x{word:02X}\n")
                except OSError as error:  # disk full, say: the file's name, not a bare errno line
                    broken.append(OutputError(error.strerror or str(error), source=trace))

            clock = SimClock(sim_speed if sim_speed > 0 else math.inf)
            board = VirtualBoard(make_sim(), clock, record if trace_file else None)
            try:
                yield Robot(HardwareBody(Link(board, clock, SIM_PORT), board), SIM_PORT, board)
            finally:
                board.close()
            if broken:  # only when nothing else is on its way out, which would say more
                raise broken[0]
        else:
            from dogbot.hardware.ppdev import PARPORT, NoSuchPort, PpdevPort, is_parport

            try:
                device = PpdevPort.open(port)
            except NoSuchPort as error:
                if is_parport(port):
                    raise
                # Most likely a typo of a port name: say which names there are.
                raise NoSuchPort(f"{error.message}; --port takes {either([f'{PARPORT}N', SIM_PORT, *also])}",
                                 source=port) from None
            with device:
                yield Robot(HardwareBody(Link(device, WallClock(), port)), port)
    finally:
        if trace_file is not None:
            try:
                trace_file.close()
            except OSError as error:  # the last lines could not be flushed: one line, naming the file
                if sys.exc_info()[0] is None:  # (an error already on its way out is the one to tell)
                    raise OutputError(error.strerror or str(error), source=trace) from None


def _open_trace(trace: str | Path) -> TextIO:
    """The trace file, opened to append. Like every output, only a regular file: a FIFO would
    block the open for good (before the link is up, so no STOP could follow), and a symlink
    would send the log elsewhere. O_NONBLOCK keeps the open itself from waiting on a FIFO
    that appears after the check."""
    check_target(trace)
    try:
        fd = os.open(trace, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK, 0o666)
    except OSError as error:
        raise OutputError(error.strerror or str(error), source=trace) from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OutputError("exists and is not a regular file; not writing the trace there", source=trace)
    os.set_blocking(fd, True)
    return open(fd, "a", encoding="utf-8", buffering=1)  # noqa: SIM115 - closed as the block ends
