"""The host side of the parallel-port protocol, over any register-level port.

A ``Port`` is the three registers of a PC parallel port (data, control,
status), as ppdev exposes them; the real one is ``ppdev.PpdevPort``, the
virtual robot is ``virtual_board.VirtualBoard``. ``Link`` speaks the protocol
of ``protocol.py`` over a port: put a word on the data lines, pulse nSTROBE,
wait for BUSY to clear, read the six sensors through the two banks.
"""

from __future__ import annotations

import time
from typing import Protocol

from dogbot.errors import HardwareError
from dogbot.hardware.protocol import (
    ALL_STOP,
    BUSY_RISE_S,
    SELECT_SETTLE_S,
    STROBE_PULSE_S,
    busy,
    control_byte,
    read_bank,
)
from dogbot.interrupt import check_interrupt
from dogbot.vocabulary import SENSORS, SensorTuple


class Port(Protocol):
    def write_data(self, value: int) -> None: ...

    def write_control(self, value: int) -> None: ...

    def read_status(self) -> int: ...

    def close(self) -> None:
        """Release the port; safe to call twice."""


class Clock(Protocol):
    def now(self) -> float: ...

    def sleep(self, seconds: float) -> None: ...


class WallClock:
    """Real time, for the real robot."""

    def now(self) -> float:
        return time.monotonic()

    def sleep(self, seconds: float) -> None:
        time.sleep(seconds)


POLL_S = 0.002
"""BUSY poll interval: a tenth of a servo frame, far below a phase (>= 200 ms)."""


class Link:
    """The protocol over a port. ``name`` appears in error messages."""

    def __init__(self, port: Port, clock: Clock, name: str) -> None:
        self.port = port
        self.clock = clock
        self.name = name
        self.bank = 0
        self.last_word: int | None = None
        port.write_control(control_byte(bank=0, strobe=False))

    def send(self, word: int) -> None:
        """Put ``word`` on the data lines and pulse nSTROBE; the boards latch it on the edge."""
        self.port.write_data(word)
        self.port.write_control(control_byte(bank=self.bank, strobe=True))
        try:
            self.clock.sleep(STROBE_PULSE_S)
        finally:
            # Whatever happened in the pulse, release the line: a strobe left asserted would
            # swallow the edge of the next word, the fail-safe STOP among them.
            self.port.write_control(control_byte(bank=self.bank, strobe=False))
        self.last_word = word

    def busy(self) -> bool:
        return busy(self.port.read_status())

    def wait_started(self) -> None:
        """Wait for BUSY to rise after a strobe: the boards start at their next frame
        (protocol.BUSY_RISE_S), so "not busy" right after a strobe means nothing yet."""
        self._wait_while(False, BUSY_RISE_S, "rise", "boards off or not listening")

    def wait_idle(self, timeout: float) -> None:
        """Wait for BUSY to clear; HardwareError when it does not within ``timeout`` s."""
        self._wait_while(True, timeout, "clear", "link lost or a board hung")

    def _wait_while(self, busy: bool, timeout: float, verb: str, likely: str) -> None:
        deadline = self.clock.now() + timeout
        while self.busy() == busy:
            if self.clock.now() >= deadline:
                word = "none" if self.last_word is None else f"0x{self.last_word:02X}"
                raise HardwareError(
                    f"BUSY did not {verb} within {timeout:.2f} s after word {word} ({likely})", source=self.name
                )
            self.clock.sleep(POLL_S)
            # Ctrl-C is deferred (pymunk in the virtual robot would swallow it);
            # between polls nothing is half done, so honour it here, mid-phase.
            check_interrupt()

    def _select(self, bank: int) -> None:
        if bank != self.bank:
            self.port.write_control(control_byte(bank=bank, strobe=False))
            self.bank = bank
            self.clock.sleep(SELECT_SETTLE_S)  # the lines still show the old bank for a while

    def read_sensors(self) -> SensorTuple:
        """The six touch sensors in ``SENSORS`` order, bank 0 then bank 1 (left selected at 0)."""
        touched: dict[str, bool] = {}
        for bank in (0, 1):
            self._select(bank)
            touched.update(read_bank(bank, self.port.read_status()))
        self._select(0)
        return tuple(touched[name] for name in SENSORS)  # type: ignore[return-value]

    def stop(self) -> None:
        """The fail-safe: all-STOP on the data lines, strobed. The strobe is released first, so
        the STOP's edge is there even when an earlier pulse was left asserted."""
        self.port.write_control(control_byte(bank=self.bank, strobe=False))
        self.send(ALL_STOP)
