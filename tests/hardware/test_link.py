"""The host protocol against a pin-level fake port written from the wiring spec,
not from protocol.py's helpers, so an inversion wrong in both would show."""

from __future__ import annotations

import itertools

import pytest

from dogbot.errors import HardwareError
from dogbot.hardware.link import Link
from dogbot.hardware.protocol import STROBE_PULSE_S
from dogbot.vocabulary import SENSORS
from tests.support.fakes import Clock

# The wiring of firmware/PROTOCOL.md: bank 0 nERROR=SL SELECT=SR PAPEROUT=TS1 nACK=TS2; bank 1 nERROR=TS3 SELECT=TS4.
BANK_PINS = ({"nERROR": "SL", "SELECT": "SR", "PAPEROUT": "TS1", "nACK": "TS2"}, {"nERROR": "TS3", "SELECT": "TS4"})
STATUS_BIT = {"nERROR": 3, "SELECT": 4, "PAPEROUT": 5, "nACK": 6}


LINGER_S = 20e-6
"""How long the fake's lines keep the old bank after nSELECTIN switches (pull-ups against cable capacitance)."""


class PinPort:
    """Pin levels (True = high) behind the PC's registers."""

    def __init__(self, clock: Clock) -> None:
        self.clock = clock
        self.touched = dict.fromkeys(SENSORS, False)
        self.busy_pin = False
        self.data = 0
        self.strobe_pin = True
        self.selectin_pin = True
        self.old_bank_until = 0.0  # the cable's capacitance: the old bank lingers after a switch
        self.events: list[tuple[float, str, int]] = []

    def write_data(self, value: int) -> None:
        self.data = value
        self.events.append((self.clock.now(), "data", value))

    def write_control(self, value: int) -> None:
        strobe_pin = not value & 0x01  # the PC inverts nSTROBE
        if strobe_pin != self.strobe_pin:
            self.events.append((self.clock.now(), "strobe-low" if not strobe_pin else "strobe-high", self.data))
        self.strobe_pin = strobe_pin
        selectin_pin = not value & 0x08  # and nSELECTIN
        if selectin_pin != self.selectin_pin:
            self.old_bank_until = self.clock.now() + LINGER_S
        self.selectin_pin = selectin_pin

    def read_status(self) -> int:
        bank = 0 if self.selectin_pin else 1  # bank 1 while nSELECTIN is low
        if self.clock.now() < self.old_bank_until:
            bank = 1 - bank  # not settled: the lines still show the bank before the switch
        status = 0x07
        for pin, bit in STATUS_BIT.items():
            sensor = BANK_PINS[bank].get(pin)
            level = not self.touched[sensor] if sensor else True  # touched pulls to ground; unused pulled up
            status |= level << bit
        status |= (not self.busy_pin) << 7  # the PC inverts BUSY
        return status

    def close(self) -> None:
        pass


@pytest.fixture
def port() -> PinPort:
    return PinPort(Clock())


def test_all_64_sensor_readings_come_back_through_the_banks(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    for values in itertools.product((False, True), repeat=6):
        port.touched = dict(zip(SENSORS, values))
        assert link.read_sensors() == values
        assert port.selectin_pin  # left at bank 0


def test_send_sets_data_before_the_strobe_edge_and_releases_it(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    port.events.clear()
    link.send(0x69)
    (t0, kind0, v0), (t1, kind1, v1), (t2, kind2, _) = port.events
    assert (kind0, v0) == ("data", 0x69)
    assert (kind1, v1) == ("strobe-low", 0x69)  # the boards latch 0x69 on this edge
    assert kind2 == "strobe-high"
    assert t2 - t1 >= STROBE_PULSE_S
    assert link.last_word == 0x69


def test_busy_follows_the_inverted_status_bit(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    assert not link.busy()
    port.busy_pin = True
    assert link.busy()


def test_busy_that_never_clears_is_a_timeout(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    link.send(0x96)
    port.busy_pin = True
    start = port.clock.now()
    with pytest.raises(HardwareError, match=r"fake: BUSY did not clear within 0.30 s after word 0x96"):
        link.wait_idle(0.3)
    assert 0.3 <= port.clock.now() - start < 0.31


def test_wait_idle_returns_once_busy_clears(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    port.busy_pin = True
    original = port.clock.sleep

    def sleep(seconds: float) -> None:
        original(seconds)
        port.busy_pin = port.clock.now() < 0.1

    port.clock.sleep = sleep  # type: ignore[method-assign]
    link.wait_idle(1.0)
    assert 0.1 <= port.clock.now() < 0.11


def test_a_stop_after_a_failed_strobe_release_still_gives_the_boards_an_edge(port: PinPort) -> None:
    """A write that fails while nSTROBE is asserted leaves it asserted; the STOP that follows
    must release it first, or the boards see no edge and keep the last stroke going."""
    link = Link(port, port.clock, "fake")
    write = port.write_control
    failures = iter([OSError("link hiccup")])

    def release_fails_once(value: int) -> None:
        if not value & 0x01 and not port.strobe_pin:  # releasing an asserted strobe
            error = next(failures, None)
            if error is not None:
                raise error
        write(value)

    port.write_control = release_fails_once  # type: ignore[method-assign]
    with pytest.raises(OSError):
        link.send(0x69)
    assert not port.strobe_pin  # left asserted
    link.stop()
    edges = [data for _, event, data in port.events if event == "strobe-low"]
    assert edges[-1] == 0x00 and port.strobe_pin


def test_ctrl_c_in_the_strobe_pulse_still_releases_the_line(port: PinPort) -> None:
    link = Link(port, port.clock, "fake")
    sleep = port.clock.sleep

    def interrupted(seconds: float) -> None:
        sleep(seconds)
        raise KeyboardInterrupt

    port.clock.sleep = interrupted  # type: ignore[method-assign]
    with pytest.raises(KeyboardInterrupt):
        link.send(0x69)
    assert port.strobe_pin

