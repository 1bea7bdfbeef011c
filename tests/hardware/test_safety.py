"""Every way out of a robot episode leaves all-STOP latched, the port released, one line."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from dogbot.errors import HardwareError, Interrupted
from dogbot.hardware import connect, ppdev
from dogbot.hardware.protocol import ALL_STOP, CONTROL_STROBE, STOP
from dogbot.hardware.virtual_board import VirtualBoard
from dogbot.replay import command, replay
from tests.support.fakes import Clock, FakeDevice


class Boards(list):  # type: ignore[type-arg]
    """Collects the virtual boards a replay creates."""


@pytest.fixture
def boards(monkeypatch: pytest.MonkeyPatch) -> Boards:
    made = Boards()

    class Recorded(VirtualBoard):
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*args, **kwargs)
            made.append(self)

    monkeypatch.setattr(connect, "VirtualBoard", Recorded)
    return made


def _hook(monkeypatch: pytest.MonkeyPatch, at_step: int, action) -> None:  # type: ignore[no-untyped-def]
    """Make the program call ``action()`` when it decides step ``at_step``."""
    original = command.controller_for

    def controller_for(key):  # type: ignore[no-untyped-def]
        inner = original(key)

        class Hooked:
            steps = 0

            def reset(self) -> None:
                inner.reset()

            def __call__(self, sensors):  # type: ignore[no-untyped-def]
                self.steps += 1
                if self.steps == at_step:
                    action()
                return inner(sensors)

        return Hooked()

    monkeypatch.setattr(command, "controller_for", controller_for)


def _assert_stopped(board: VirtualBoard) -> None:
    assert board.last_word == ALL_STOP  # the last word the legs latched
    assert board.codes == (STOP,) * 4  # and run: not still their last swing
    assert board.data == ALL_STOP  # still on the data lines
    assert not board.control & CONTROL_STROBE  # and the strobe pulse finished
    assert board.closed


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["SIGINT", "SIGTERM", "SIGHUP"])
def test_a_signal_mid_episode_stops_the_legs(best_json: Path, boards: Boards, monkeypatch: pytest.MonkeyPatch,
                                             signum: int) -> None:
    # A real signal, through the deferred-interrupt handler the replay installs: Ctrl-C, kill,
    # or the terminal closing. Unhandled, SIGTERM and SIGHUP would end Python with no finally.
    # The tests may run under nohup, whose ignored SIGHUP a run keeps ignored (the next test):
    # start from the default, as a run from a terminal does.
    default = signal.signal(signum, signal.SIG_DFL) if signum != signal.SIGINT else None
    _hook(monkeypatch, 5, lambda: os.kill(os.getpid(), signum))
    lines: list[str] = []
    try:
        with pytest.raises(Interrupted) as caught:
            replay(str(best_json), port="sim", sim_speed=0, echo=lines.append)
    finally:
        if default is not None:
            signal.signal(signum, default)
    assert caught.value.exit_code == 130
    assert str(caught.value) == "interrupted on sim: all legs STOP (0x00 strobed), port released"
    (board,) = boards
    _assert_stopped(board)
    assert 4 <= len(board.cycles) <= 6  # it stopped at step 5, not at the end of the episode


def test_an_exception_in_the_program_still_stops(best_json: Path, boards: Boards, monkeypatch: pytest.MonkeyPatch) -> None:
    def boom() -> None:
        raise RuntimeError("program crashed")

    _hook(monkeypatch, 3, boom)
    with pytest.raises(RuntimeError, match="program crashed"):
        replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    _assert_stopped(boards[0])


def test_any_other_error_with_a_stop_that_could_not_be_written_still_says_so(best_json: Path, boards: Boards,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    # The program fails, and then the link is lost under the halt's STOP: the program's error
    # goes on as it is, but the user must still learn that only the watchdog will stop the legs.
    def boom() -> None:
        raise RuntimeError("program crashed")

    def write_data(self: VirtualBoard, value: int) -> None:
        if value == ALL_STOP and self.latched:
            raise HardwareError("link lost: No such device", source="sim")
        self.data = value

    _hook(monkeypatch, 3, boom)
    monkeypatch.setattr(VirtualBoard, "write_data", write_data)
    lines: list[str] = []
    with pytest.raises(RuntimeError, match="program crashed"):
        replay(str(best_json), port="sim", sim_speed=0, echo=lines.append)
    assert lines[-1] == ("STOP could not be written (sim: link lost: No such device); "
                         "the boards stop on their own within 1 s")


def test_busy_stuck_is_a_timeout_after_the_stop(best_json: Path, boards: Boards, monkeypatch: pytest.MonkeyPatch) -> None:
    working = VirtualBoard.busy.fget
    monkeypatch.setattr(VirtualBoard, "busy", property(lambda self: len(self.latched) > 7 or working(self)))
    with pytest.raises(HardwareError) as caught:
        replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    message = str(caught.value)
    assert message.startswith("sim: BUSY did not clear within")
    assert message.endswith("; all legs STOP (0x00 strobed), port released")
    _assert_stopped(boards[0])


def test_boards_that_never_raise_busy_are_not_listening(best_json: Path, boards: Boards, monkeypatch: pytest.MonkeyPatch) -> None:
    # Boards unpowered: BUSY never rises after a strobe. Polling only for "not busy"
    # would race ahead and run the whole episode on a robot that does not move.
    monkeypatch.setattr(VirtualBoard, "busy", property(lambda self: False))
    with pytest.raises(HardwareError) as caught:
        replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    assert str(caught.value).startswith("sim: BUSY did not rise within 0.04 s after word 0x00 (boards off or not listening)")
    _assert_stopped(boards[0])


def test_a_lost_link_says_the_stop_could_not_be_sent(best_json: Path, boards: Boards, monkeypatch: pytest.MonkeyPatch) -> None:
    def write_data(self: VirtualBoard, value: int) -> None:
        if len(self.latched) >= 10:
            raise HardwareError("link lost: No such device", source="sim")
        self.data = value

    monkeypatch.setattr(VirtualBoard, "write_data", write_data)
    with pytest.raises(HardwareError) as caught:
        replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    assert str(caught.value) == (
        "sim: link lost: No such device; STOP could not be written (sim: link lost: No such device); "
        "the boards stop on their own within 1 s"
    )
    assert boards[0].closed


def test_real_port_without_tracker(best_json: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The ppdev path end to end on a fake device: free sensors, BUSY never up."""
    device = FakeDevice(status=0xF8)  # BUSY bit 1 = pin low = idle; every sensor line high = free
    port = device.port()  # claimed before open() is replaced by a function handing it out
    monkeypatch.setattr(ppdev.PpdevPort, "open", classmethod(lambda cls, path: port))
    monkeypatch.setattr(connect, "WallClock", lambda: Clock())
    lines: list[str] = []
    outcome = replay(str(best_json), port="/dev/parport0", steps=4, echo=lines.append)
    assert outcome.fitness is None
    assert any(line.startswith("fitness terms unknown") for line in lines)
    assert outcome.result.time == 4  # no tracker: only the step limit (or dead) ends it
    requests = [(c[1], c[2]) for c in device.calls]
    data = [arg for request, arg in requests if request == ppdev.PPWDATA]
    assert data[-1] == bytes([ALL_STOP])
    # The last data write is followed by a strobe pulse (control bit on, then off), then release.
    tail = requests[len(requests) - 1 - [r for r, _ in reversed(requests)].index(ppdev.PPWDATA) :]
    controls = [arg[0] & CONTROL_STROBE for request, arg in tail if request == ppdev.PPWCONTROL]
    assert controls == [CONTROL_STROBE, 0]
    assert tail[-1][0] == ppdev.PPRELEASE and device.closed == [FakeDevice.FD]


def test_ctrl_c_on_the_command_line(best_json: Path, tmp_path: Path) -> None:
    trace = tmp_path / "trace.txt"
    process = subprocess.Popen(
        [sys.executable, "-m", "dogbot", "replay", str(best_json), "--port", "sim", "--sim-speed", "20", "--trace", str(trace)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert process.stdout is not None
    for line in process.stdout:
        if line.strip().startswith("3  "):  # the program has decided step 3: the legs are walking
            break
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 130, stderr
    assert stderr.strip() == "Error: interrupted on sim: all legs STOP (0x00 strobed), port released"
    words = trace.read_text().split()[1::2]
    assert words[-1] == "0x00"
    assert len(words) < 3 * 50  # interrupted early, not at the end of the episode



@pytest.mark.parametrize("which", ["deferred", "interruptible"])
def test_a_signal_landing_while_the_handlers_go_in_leaves_none_behind(which: str, monkeypatch: pytest.MonkeyPatch) -> None:
    # Ctrl-C pressed just as the handlers are being put in: KeyboardInterrupt then comes out of
    # the installing itself. Every handler must be as before, or one that raises at once could
    # cut a later halt short (or one that only sets a flag would make Ctrl-C do nothing for good).
    from dogbot import interrupt

    before = {signum: signal.getsignal(signum) for signum in interrupt.DEFERRED}
    real, calls = signal.signal, []

    def signal_lands_after_the_first(signum, handler):  # type: ignore[no-untyped-def]
        old = real(signum, handler)
        calls.append(signum)
        if len(calls) == 1 + (which == "interruptible"):  # the first one inside the block under test
            raise KeyboardInterrupt
        return old

    with pytest.raises(KeyboardInterrupt):
        if which == "deferred":
            monkeypatch.setattr(interrupt.signal, "signal", signal_lands_after_the_first)
            with interrupt.deferred_interrupts():
                pass
        else:
            with interrupt.deferred_interrupts():
                inside = {signum: signal.getsignal(signum) for signum in interrupt.DEFERRED}
                monkeypatch.setattr(interrupt.signal, "signal", signal_lands_after_the_first)
                calls.append(0)  # counts as the deferred block's own: the next call is interruptible's first
                try:
                    with interrupt.interruptible():
                        pass
                finally:
                    monkeypatch.setattr(interrupt.signal, "signal", real)
                    assert {signum: signal.getsignal(signum) for signum in interrupt.DEFERRED} == inside
    monkeypatch.setattr(interrupt.signal, "signal", real)
    assert {signum: signal.getsignal(signum) for signum in interrupt.DEFERRED} == before


def test_a_signal_the_process_ignores_stays_ignored() -> None:
    """nohup starts a run with SIGHUP ignored; deferring signals must not undo that."""
    from dogbot.interrupt import deferred_interrupts

    previous = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with deferred_interrupts():
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGHUP)  # ignored: no KeyboardInterrupt at the block's end
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, previous)


def test_sigterm_at_a_prompt_raises_at_once_but_an_ignored_sighup_stays_ignored() -> None:
    """calibrate --port waits on a person for each pose: a kill must not wait for the answer
    (and then strobe a swing), as Ctrl-C does not; nohup's ignored SIGHUP stays ignored there too."""
    import time

    from dogbot.interrupt import deferred_interrupts, interruptible

    previous = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    try:
        with pytest.raises(KeyboardInterrupt), deferred_interrupts(), interruptible():
            os.kill(os.getpid(), signal.SIGHUP)
            assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)  # a prompt's wait: the signal ends it
            raise AssertionError("SIGTERM waited for the prompt")
        assert signal.getsignal(signal.SIGHUP) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGHUP, previous)


def test_a_trace_that_cannot_be_written_names_it_and_the_legs_still_stop(best_json: Path, boards: Boards,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    from dogbot.errors import OutputError
    from dogbot.hardware import connect

    # A disk that fills up mid-episode: the trace opens, then every write fails. (/dev/full
    # itself is refused as a trace target now, as every device is.)
    monkeypatch.setattr(connect, "_open_trace", lambda trace: open("/dev/full", "a", encoding="utf-8", buffering=1))
    with pytest.raises(OutputError) as caught:
        replay(str(best_json), port="sim", sim_speed=0, trace="words.txt", echo=lambda line: None)
    assert str(caught.value) == "words.txt: No space left on device"
    _assert_stopped(boards[0])



def test_a_trace_that_first_fails_on_the_halts_stop_still_stops_the_legs(best_json: Path, boards: Boards,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    # The disk fills just as the episode's final STOP is logged: the legs must take the STOP
    # all the same, and the halt must not raise out of the runner's finally.
    from dogbot.errors import OutputError
    from dogbot.hardware.robot_body import HardwareBody

    class FullFromTheHalt:
        full = False

        def write(self, line: str) -> None:
            if self.full:
                raise OSError(28, "No space left on device")

        def close(self) -> None:
            pass

    trace = FullFromTheHalt()
    real_halt = HardwareBody.halt

    def halt(self: HardwareBody) -> None:
        trace.full = True
        real_halt(self)

    monkeypatch.setattr(connect, "_open_trace", lambda path: trace)
    monkeypatch.setattr(HardwareBody, "halt", halt)
    with pytest.raises(OutputError) as caught:
        replay(str(best_json), port="sim", sim_speed=0, trace="words.txt", steps=5, echo=lambda line: None)
    assert str(caught.value) == "words.txt: No space left on device"
    _assert_stopped(boards[0])


def test_a_second_ctrl_c_while_the_stop_is_reported_keeps_the_line(best_json: Path, boards: Boards,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    # Ctrl-C pressed twice: the second lands while stop_report turns the first into its line.
    # Signals must still be deferred then, or a bare KeyboardInterrupt replaces the line.
    from dogbot.hardware import safety

    class SecondCtrlC(Interrupted):
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            os.kill(os.getpid(), signal.SIGINT)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(safety, "Interrupted", SecondCtrlC)
    _hook(monkeypatch, 5, lambda: os.kill(os.getpid(), signal.SIGINT))
    try:
        with pytest.raises(Interrupted) as caught:
            replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    except KeyboardInterrupt:  # the bug: caught here, so that it fails this test, not the session
        pytest.fail("the second Ctrl-C replaced stop_report's line by a KeyboardInterrupt")
    assert str(caught.value) == "interrupted on sim: all legs STOP (0x00 strobed), port released"
    _assert_stopped(boards[0])


def test_a_stop_that_cannot_be_written_at_a_normal_end_is_an_error(best_json: Path, boards: Boards,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    # The episode ran to its end and the port went away under the final STOP: "done" and exit 0
    # would tell the user the legs stopped when only the boards' watchdog will stop them.
    from dogbot.hardware.link import Link

    real_stop = Link.stop

    def stop_fails_after_steps(self: Link) -> None:
        if any(boards[0].latched):  # a behaviour was strobed: this is the episode's end, not the start
            raise HardwareError("link lost: No such device", source="sim")
        real_stop(self)

    monkeypatch.setattr(Link, "stop", stop_fails_after_steps)
    lines: list[str] = []
    with pytest.raises(HardwareError) as caught:
        replay(str(best_json), port="sim", steps=2, sim_speed=0, echo=lines.append)
    assert str(caught.value) == ("sim: the episode ended, but STOP could not be written (sim: link lost: No such "
                                 "device); the boards stop on their own within 1 s")
    assert not any(line.startswith("done") for line in lines)
