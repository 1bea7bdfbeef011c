"""The virtual robot: same trajectory and fitness as the simulator; board behaviour at the registers."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import pytest

from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.hardware.gaits import CYCLES, GAITS, RESYNC, needs_resync
from dogbot.hardware.link import Link
from dogbot.hardware.protocol import ALL_STOP, FRAME_S, START_PHASES, WATCHDOG_S, busy, control_byte
from dogbot.hardware.robot_body import HardwareBody
from dogbot.hardware.virtual_board import VirtualBoard
from dogbot.programfile import load_program
from dogbot.replay import replay


def _setup(spec: str) -> tuple[Experiment, object, int]:
    loaded = load_program(spec)
    experiment = Experiment.from_config(loaded.config)
    return experiment, controller_for(behaviour_key(loaded.tree, loaded.record["typing"])), loaded.record["seed"]


@pytest.mark.parametrize("entry", range(0, 10, 2))
def test_port_sim_follows_the_simulator_exactly(best_json: Path, entry: int) -> None:
    experiment, controller, seed = _setup(f"{best_json.parent / 'hall_of_fame.json'}#{entry}")
    for trial_seed in (seed, 99):
        sim = experiment.make_body()
        plain = experiment.run(controller, trial_seed, body=sim, referee=sim)
        board = VirtualBoard(experiment.make_body())
        robot = experiment.run(controller, trial_seed, body=HardwareBody(Link(board, board.clock, "sim"), board), referee=board)
        assert robot.trajectory == plain.trajectory  # actions, sensors read through the banks, poses
        assert experiment.fitness(robot) == experiment.fitness(plain)
        # Every program step was one whole gait cycle on the wire (the reset's settling
        # all-STOP and the resyncs before a change of behaviour are none).
        actions = [step.action for step in robot.trajectory]
        assert board.cycles[: robot.time] == actions
        words, previous = [RESYNC.word], None
        for action in actions:
            words += [RESYNC.word] * needs_resync(previous, action) + list(GAITS[action])
            previous = action
        assert board.latched[: len(words)] == words


def test_replay_port_sim_matches_plain_replay(best_json: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    record = json.loads(best_json.read_text())
    plain = replay(str(best_json), echo=lambda line: None)
    slept: list[float] = []
    monkeypatch.setattr(time, "sleep", slept.append)  # sim_speed=0: virtual time only, no real waiting
    robot = replay(str(best_json), port="sim", sim_speed=0, echo=lambda line: None)
    assert slept == []
    assert robot.fitness == plain.fitness == record["episode_fitness"]
    assert robot.result.trajectory == plain.result.trajectory
    assert robot.latched is not None and robot.latched[-1] == ALL_STOP


@pytest.fixture
def board(best_json: Path) -> VirtualBoard:
    experiment, _, _ = _setup(str(best_json))
    board = VirtualBoard(experiment.make_body())
    board.reset(0)
    return board


def _strobe(board: VirtualBoard, word: int) -> None:
    board.write_data(word)
    board.write_control(control_byte(bank=0, strobe=True))
    board.write_control(control_byte(bank=0, strobe=False))


def test_boards_latch_only_on_the_strobe_edge(board: VirtualBoard) -> None:
    board.write_data(0x69)
    assert board.latched == []  # data alone does nothing
    board.write_control(control_byte(bank=0, strobe=True))
    board.write_control(control_byte(bank=0, strobe=True))  # held low: still one edge
    board.write_control(control_byte(bank=1, strobe=False))
    assert board.latched == [0x69]


def test_busy_rises_at_the_next_frame_and_lasts_the_phase(board: VirtualBoard) -> None:
    board.clock.sleep(0.007)  # strobe 7 ms into a frame, as the firmware sees it
    _strobe(board, GAITS["FORW"][0])
    board.clock.sleep(FRAME_S - 0.007 - 0.001)
    assert not busy(board.read_status())  # the legs start at the frame boundary
    board.clock.sleep(0.002)
    assert busy(board.read_status())
    board.clock.sleep(CYCLES["FORW"][0].seconds - 0.002)
    assert busy(board.read_status())
    board.clock.sleep(0.002)
    assert not busy(board.read_status())


def _run(board: VirtualBoard, word: int) -> None:
    """Strobe ``word`` and let it run out (the legs start at the next frame)."""
    _strobe(board, word)
    board.clock.sleep(FRAME_S + max(phase.seconds for phases in CYCLES.values() for phase in phases))
    board.read_status()


def test_robot_moves_only_when_a_whole_cycle_completes(board: VirtualBoard) -> None:
    start = board.pose()
    _run(board, GAITS["FORW"][0])
    assert board.pose() == start and board.cycles == []
    _run(board, GAITS["FORW"][1])  # the second phase ends the cycle: no planting phase
    assert board.cycles == ["FORW"] and board.phases == START_PHASES
    x, y, _ = board.pose()
    assert math.hypot(x - start[0], y - start[1]) > 5  # about one 12 cm step


def test_an_interrupted_cycle_does_not_move_the_robot(board: VirtualBoard) -> None:
    start = board.pose()
    _strobe(board, GAITS["LEFT"][0])
    board.clock.sleep(0.05)
    _strobe(board, ALL_STOP)  # Ctrl-C: halt mid-phase
    board.clock.sleep(1.0)
    board.read_status()
    assert board.cycles == []  # a lone all-STOP is no cycle (IDLE is two), LEFT never happened
    assert board.pose() == start and board.phases == START_PHASES


def test_watchdog_stops_a_cycle_left_hanging(board: VirtualBoard) -> None:
    _strobe(board, GAITS["RIGHT"][0])
    board.clock.sleep(WATCHDOG_S + 0.01)
    board.read_status()
    assert board.watchdog_trips == 1 and board.phases == START_PHASES
    _strobe(board, GAITS["RIGHT"][1])  # the rest of the cycle no longer counts
    _strobe(board, ALL_STOP)
    board.clock.sleep(1.0)
    board.read_status()
    assert "RIGHT" not in board.cycles


def test_port_sim_says_once_that_it_runs_at_the_robots_pace(best_json: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from click.testing import CliRunner

    from dogbot.cli import main

    monkeypatch.setattr(time, "sleep", lambda seconds: None)  # the pacing's waits, skipped
    output = CliRunner().invoke(main, ["replay", str(best_json), "--port", "sim", "--steps", "2"]).output
    pace = [line for line in output.splitlines() if "pace" in line]
    assert pace == ["the virtual robot runs at the robot's pace (real time); --sim-speed N runs it N times faster, "
                    "--sim-speed 0 without waiting"]
    assert output.splitlines()[1] == pace[0]  # before the steps start
    faster = CliRunner().invoke(main, ["replay", str(best_json), "--port", "sim", "--steps", "2", "--sim-speed", "4"])
    assert "runs at 4 times the robot's pace" in faster.output
    for port, speed in (("sim", "0"), (None, "1")):  # no waiting, or no virtual robot: nothing to say
        args = ["replay", str(best_json), "--steps", "2", "--sim-speed", speed] + (["--port", port] if port else [])
        assert "pace" not in CliRunner().invoke(main, args).output
def test_the_legs_walk_what_their_phase_bits_make_of_the_words(board: VirtualBoard) -> None:
    """The phase bit's hazard: a leg reset behind the host's back runs the other phase's stroke.
    Here the watchdog resets all four mid-cycle, and FORW's words then walk BACK."""
    _run(board, GAITS["FORW"][0])
    board.clock.sleep(WATCHDOG_S)
    board.read_status()
    assert board.watchdog_trips == 1 and board.phases == START_PHASES
    _run(board, GAITS["FORW"][1])
    _run(board, GAITS["FORW"][0])
    assert board.cycles == ["BACK"]  # FORW's words, one phase out of step, are BACK's
    assert board.strokes[-2:] == [p.strokes for p in CYCLES["BACK"]]
    _run(board, RESYNC.word)  # the host's resync puts every leg back at its start phase
    _run(board, GAITS["FORW"][0])
    _run(board, GAITS["FORW"][1])
    assert board.cycles == ["BACK", "FORW"]


def test_a_lone_all_stop_is_the_resync_and_two_are_an_idle_cycle(board: VirtualBoard) -> None:
    _run(board, ALL_STOP)
    assert board.cycles == []
    _run(board, ALL_STOP)
    assert board.cycles == ["STOP"]
    _run(board, ALL_STOP)
    _run(board, GAITS["LEFT"][0])
    _run(board, GAITS["LEFT"][1])
    assert board.cycles == ["STOP", "LEFT"]


def test_the_body_resyncs_before_a_change_of_behaviour_and_stops_on_halt(board: VirtualBoard) -> None:
    body = HardwareBody(Link(board, board.clock, "sim"), board)
    body.reset(0)
    plan = ["FORW", "FORW", "LEFT", "STOP", "LEFT", "RIGHT", "BACK", "BACK"]
    for action in plan:
        body.step(action)
    body.halt()
    g, stop = GAITS, ALL_STOP
    assert board.latched == [stop, *g["FORW"], *g["FORW"], stop, *g["LEFT"], stop, stop, *g["LEFT"],
                             stop, *g["RIGHT"], stop, *g["BACK"], *g["BACK"], stop]
    assert board.cycles == plan and body.previous is None


def test_port_sim_draws_the_episodes_gait_as_the_simulator_does() -> None:
    """With robot.randomize each episode's gait means come from its seed; the virtual robot is
    the same robot, so it walks the same path (it used to keep the config's gait)."""
    from dogbot.config import load_config
    from dogbot.evolve.reference import WALL_FOLLOWER, program_key
    from dogbot.resources import resolve_config

    experiment = Experiment.from_config(load_config(resolve_config("maze2-randomized")))
    assert experiment.config.robot.randomize is not None
    controller = controller_for(program_key(WALL_FOLLOWER))
    for seed in (3, 7):
        plain = experiment.run(controller, seed)
        board = VirtualBoard(experiment.make_body())
        robot = experiment.run(controller, seed, body=HardwareBody(Link(board, board.clock, "sim"), board), referee=board)
        assert robot.trajectory == plain.trajectory
