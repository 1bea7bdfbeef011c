"""calibrate --port: cycles run over the link, poses recorded, the fit closes the loop."""

from __future__ import annotations

from pathlib import Path

import pytest

from dogbot.errors import ConfigError
from dogbot.hardware import connect, ppdev
from dogbot.hardware.calibrate import calibrate, read_observations
from dogbot.hardware.measure import measure, parse_pose
from dogbot.hardware.protocol import ALL_STOP
from dogbot.sim.gait import GaitModel, Motion
from tests.support.fakes import Clock, FakeDevice

GAIT = GaitModel({"FORW": Motion(9.0, -0.2, 0.5, 0.02), "LEFT": Motion(0.0, 0.35, 0.3, 0.03)})


def test_virtual_robot_calibrates_back_to_its_gait(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    written = measure("sim", csv, ["FORW", "LEFT"], 80, ask=_no_questions, say=lambda line: None, gait=GAIT)
    assert written == 160
    fits, _, _ = calibrate(csv)
    for f in fits:
        truth = GAIT.motions[f.behaviour]
        assert abs(f.step.mean - truth.step) < 4 * f.step.mean_se + 0.1
        assert abs(f.turn.mean - truth.turn) < 4 * f.turn.mean_se + 0.005
        assert abs(f.turn.sd - truth.turn_sd) < 4 * f.turn.sd_se + 0.005


def test_the_shipped_example_is_what_port_sim_records(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    measure("sim", csv, ["FORW", "BACK", "LEFT", "RIGHT"], 10, ask=_no_questions, say=lambda line: None)
    example = (Path(__file__).resolve().parents[2] / "calibration" / "example.csv").read_text()
    rows = [line for line in example.splitlines() if not line.startswith("#")]
    assert rows == csv.read_text().splitlines()


def _no_questions(question: str) -> str:
    raise AssertionError(f"the virtual robot should not ask: {question}")


def test_real_port_asks_for_each_pose(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    device = FakeDevice(status=0xF8)
    port = device.port()
    monkeypatch.setattr(ppdev.PpdevPort, "open", classmethod(lambda cls, path: port))
    monkeypatch.setattr(connect, "WallClock", Clock)
    answers = iter(["10 20 90", "oops", "10, 31, 85", "11 42 80.5"])
    questions: list[str] = []
    said: list[str] = []

    def ask(question: str) -> str:
        questions.append(question)
        return next(answers)

    csv = tmp_path / "obs.csv"
    assert measure("/dev/parport0", csv, ["FORW"], 2, ask=ask, say=said.append) == 2
    assert questions[0] == "FORW start pose (x y heading)"
    assert questions[-1] == "FORW after cycle 2/2 (x y heading)"
    assert any(line.startswith("  three numbers please") for line in said)
    rows = read_observations(csv)
    assert [(o.behaviour, o.start[:2], o.end[:2]) for o in rows] == [("FORW", (10, 20), (10, 31)), ("FORW", (10, 31), (11, 42))]
    data = [c[2] for c in device.calls if c[1] == ppdev.PPWDATA]
    assert data.count(bytes([0x69])) == 2  # two FORW cycles went out
    assert data[-1] == bytes([ALL_STOP]) and device.closed == [FakeDevice.FD]


@pytest.mark.parametrize(("text", "pose"), [("1 2 3", (1, 2, 3)), ("1,2,3", (1, 2, 3)), ("1 2", None), ("a b c", None), ("1 2 inf", None)])
def test_parse_pose(text: str, pose: tuple | None) -> None:
    assert parse_pose(text) == pose


def test_virtual_robot_never_appends_to_a_file_of_measurements(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    measured = "behaviour,x0,y0,heading0,x1,y1,heading1\nFORW,0,0,90,1,12,88\n"
    csv.write_text(measured)
    with pytest.raises(ConfigError, match="already holds observations; --port sim records simulated cycles only"):
        measure("sim", csv, ["FORW"], 2, ask=_no_questions, say=lambda line: None, gait=GAIT)
    assert csv.read_text() == measured


def _real_port(monkeypatch: pytest.MonkeyPatch) -> FakeDevice:
    device = FakeDevice(status=0xF8)
    port = device.port()
    monkeypatch.setattr(ppdev.PpdevPort, "open", classmethod(lambda cls, path: port))
    monkeypatch.setattr(connect, "WallClock", Clock)
    return device


def test_ctrl_c_at_a_pose_prompt_stops_the_legs_and_keeps_the_rows(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from click.testing import CliRunner

    from dogbot.cli import main

    device = _real_port(monkeypatch)
    csv = tmp_path / "obs.csv"
    # Two poses typed, then the input ends: click's prompt says Abort, as on Ctrl-C.
    result = CliRunner().invoke(main, ["calibrate", str(csv), "--port", "/dev/parport0", "--behaviour", "FORW",
                                       "--cycles", "3"], input="10 20 90\n10 31 85\n")
    assert result.exit_code == 130, result.output
    assert "Error: interrupted on /dev/parport0: all legs STOP (0x00 strobed), port released" in result.output.splitlines()
    data = [c[2] for c in device.calls if c[1] == ppdev.PPWDATA]
    assert data[-1] == bytes([ALL_STOP]) and device.closed == [FakeDevice.FD]
    assert len(read_observations(csv)) == 1  # the cycle measured before the interrupt is kept


def test_a_link_lost_as_the_session_starts_still_ends_with_the_stop(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from dogbot.errors import HardwareError
    from dogbot.hardware.robot_body import HardwareBody

    device = _real_port(monkeypatch)

    def lost(self, seed=0):  # type: ignore[no-untyped-def]
        raise HardwareError("link lost: No such device", source="/dev/parport0")

    monkeypatch.setattr(HardwareBody, "reset", lost)
    with pytest.raises(HardwareError) as caught:
        measure("/dev/parport0", tmp_path / "obs.csv", ["FORW"], 2, ask=_no_questions, say=lambda line: None)
    assert str(caught.value).endswith("; all legs STOP (0x00 strobed), port released")
    data = [c[2] for c in device.calls if c[1] == ppdev.PPWDATA]
    assert data[-1] == bytes([ALL_STOP])


def test_observations_that_are_not_text_are_one_line(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    csv.write_bytes(b"\xff\xfe\x00\n")
    with pytest.raises(ConfigError) as caught:
        measure("sim", csv, ["FORW"], 2, ask=_no_questions, say=lambda line: None, gait=GAIT)
    assert str(caught.value) == f"{csv}: not utf-8 text"



def test_rows_recorded_after_a_last_line_without_newline_start_a_line_of_their_own(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    csv.write_text("# measured on the kitchen floor\nbehaviour,x0,y0,heading0,x1,y1,heading1")  # no final newline
    assert measure("sim", csv, ["FORW"], 2, ask=_no_questions, say=lambda line: None, gait=GAIT) == 2
    lines = csv.read_text().splitlines()
    assert lines[1] == "behaviour,x0,y0,heading0,x1,y1,heading1" and lines[2].startswith("FORW,")
    assert len(read_observations(csv)) == 2


def test_a_file_of_comments_and_a_header_is_not_taken_for_measurements(tmp_path: Path) -> None:
    csv = tmp_path / "obs.csv"
    csv.write_text("# robot 2, new feet\n\nbehaviour,x0,y0,heading0,x1,y1,heading1\n")
    assert measure("sim", csv, ["LEFT"], 2, ask=_no_questions, say=lambda line: None, gait=GAIT) == 2


@pytest.mark.parametrize("text", ["", "# robot 2, new feet\n"])
def test_a_file_without_a_header_gets_one_before_the_rows(tmp_path: Path, text: str) -> None:
    csv = tmp_path / "obs.csv"
    csv.write_text(text)
    assert measure("sim", csv, ["FORW"], 2, ask=_no_questions, say=lambda line: None, gait=GAIT) == 2
    assert len(read_observations(csv)) == 2


@pytest.mark.parametrize("kind", ["fifo", "directory"])
def test_a_target_that_cannot_take_the_rows_is_refused_before_the_robot_walks(tmp_path: Path, kind: str,
                                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    # A FIFO would block the read for good; a directory would fail only at the first row's write,
    # after the robot had walked a cycle.
    import os
    import signal

    from dogbot.errors import OutputError
    from dogbot.hardware import measure as measure_module

    target = tmp_path / "obs.csv"
    os.mkfifo(target) if kind == "fifo" else target.mkdir()
    opened: list[str] = []
    monkeypatch.setattr(measure_module, "open_robot", lambda port, *a, **k: opened.append(port))
    lines: list[str] = []

    def blocked(signum: int, frame: object) -> None:
        raise TimeoutError("measure blocked on the target")  # fail the test rather than hang the suite

    previous = signal.signal(signal.SIGALRM, blocked)
    signal.alarm(10)
    try:
        with pytest.raises(OutputError) as caught:
            measure("sim", target, ["FORW"], 2, ask=_no_questions, say=lines.append, gait=GAIT)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert str(caught.value) == f"{target}: exists and is not a regular file; not replacing it"
    assert opened == [] and lines == []
