"""The MuJoCo twin as a body of the episode runner: its sensors, its referee, halt, determinism, the commands."""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot import robot
from dogbot.cli import main
from dogbot.config import ExperimentConfig
from dogbot.episode.runner import EpisodeLimits, run_episode
from dogbot.evolve.validate_command import validate_command
from dogbot.experiment import Experiment
from dogbot.legtables import START_PHASES, STOP
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Maze
from dogbot.robot import Pose
from dogbot.twin.maze_body import MazeTwin
from dogbot.twin.settings import TwinSettings
from dogbot.vocabulary import SENSORS, TWIN

REPO = Path(__file__).resolve().parents[2]
MAZE1 = load_maze(REPO / "mazes" / "maze1.yaml")


class Constant:
    """A program that always picks one behaviour."""

    def __init__(self, action: str) -> None:
        self.action = action

    def reset(self) -> None:
        pass

    def __call__(self, sensors: tuple[bool, ...]) -> str:
        return self.action


def started_at(x: float, y: float, heading: float) -> Maze:
    return dataclasses.replace(MAZE1, start=Pose(x, y, heading))


def touched(sensors: tuple[bool, ...]) -> set[str]:
    return {name for name, on in zip(SENSORS, sensors) if on}


@pytest.fixture(scope="module")
def facing_wall() -> MazeTwin:
    """In the middle corridor facing its ceiling, the front bar's footprint edge 3 cm short of the
    ceiling's face (y = 159), clear of the corner's diagonal: the feelers reach into it."""
    return MazeTwin(started_at(70, 159 - 3 - robot.HALF_L, math.pi / 2), TwinSettings())


def test_feelers_then_front_bar_fire_on_the_wall_and_the_wall_holds(facing_wall: MazeTwin) -> None:
    result = run_episode(Constant("FORW"), facing_wall, EpisodeLimits(max_steps=6), referee=facing_wall, seed=2)
    assert touched(result.start.sensors) == {"SL", "SR"}
    readings = [touched(s.after.sensors) for s in result.trajectory]
    # The bar rings the front feet, so it touches in some cycles' end poses before a foot holds the robot off.
    assert {"SL", "SR", "TS1"} in readings and all(r <= {"SL", "SR", "TS1"} for r in readings)
    # Pushed into the wall, the robot stays out of it: the chassis' nose short of the wall's face by the feet.
    assert all(s.after.y + robot.CHASSIS_LENGTH / 2 <= 159.5 - 1 for s in result.trajectory)
    assert all(abs(s.after.heading - math.pi / 2) < 0.3 for s in result.trajectory)


def test_backing_away_clears_the_sensors(facing_wall: MazeTwin) -> None:
    result = run_episode(Constant("BACK"), facing_wall, EpisodeLimits(max_steps=2), referee=facing_wall, seed=1)
    assert touched(result.start.sensors) == {"SL", "SR"}
    assert touched(result.final.sensors) == set()
    assert result.final.y < result.start.y - 3


def test_halt_leaves_every_leg_at_stop(facing_wall: MazeTwin) -> None:
    run_episode(Constant("LEFT"), facing_wall, EpisodeLimits(max_steps=1), referee=facing_wall, seed=2)
    boards = facing_wall.walker.boards.boards
    assert [b.stroke for b in boards] == [STOP] * 4  # the last word taken up was the all-STOP of halt()
    assert tuple(b.phase for b in boards) == START_PHASES


def test_the_referee_sees_the_goal_reached() -> None:
    goal = MAZE1.goal
    twin = MazeTwin(started_at(goal.x + goal.radius + 5, goal.y, math.pi), TwinSettings())  # facing it
    twin.reset(0)
    assert twin.distance_to_goal() == pytest.approx(goal.radius + 5, abs=0.5)
    assert not twin.goal_reached() and not twin.obstacle_to_goal()
    result = run_episode(Constant("FORW"), twin, EpisodeLimits(max_steps=4), referee=twin, seed=0)
    assert result.stop_reason == "goal" and result.is_goal
    assert result.min_distance <= goal.radius < math.hypot(goal.x - result.start.x, goal.y - result.start.y)


def test_the_referee_sees_the_wall_between_at_the_start() -> None:
    twin = MazeTwin(MAZE1, TwinSettings())
    twin.reset(0)
    assert twin.obstacle_to_goal()  # the bottom corridor's ceiling stands between


def test_a_seed_gives_the_same_episode_whatever_ran_before() -> None:
    config = ExperimentConfig.model_validate({"maze": str(REPO / "mazes" / "maze1.yaml"), "episode": {"max_steps": 5}})
    program = Constant("RIGHT")
    used = Experiment.from_config(config, body_kind=TWIN)
    first = used.run(program, 7)
    other = used.run(Constant("FORW"), 8)
    again = used.run(program, 7)
    fresh = Experiment.from_config(config, body_kind=TWIN).run(program, 7)
    poses = lambda r: [(s.after.x, s.after.y, s.after.heading, s.after.sensors) for s in r.trajectory]  # noqa: E731
    assert poses(first) == poses(again) == poses(fresh)
    assert poses(used.run(program, 9)) != poses(first)  # the seed's noise matters
    assert other.final != first.final


def test_validate_on_the_twin_is_the_same_for_one_and_two_workers(best_json: Path) -> None:
    runs = []
    for workers in (1, 2):
        lines: list[str] = []
        result = validate_command(str(best_json), trials=2, settings=["episode.max_steps=3"], workers=workers,
                                  body_kind=TWIN, echo=lines.append)
        runs.append((lines, [(e.seed, e.stop_reason, e.steps) for e in result.episodes]))
        assert "on the MuJoCo twin" in lines[0]
        assert not any("record's validation" in line for line in lines)  # that record is the simulator's
    assert runs[0] == runs[1]


def test_cli_validate_and_replay_on_the_twin(best_json: Path, tmp_path: Path) -> None:
    validated = CliRunner().invoke(main, ["validate", str(best_json), "--body", "twin", "--trials", "1",
                                          "--set", "episode.max_steps=2"])
    assert validated.exit_code == 0, validated.output
    assert "1 fresh episodes" in validated.output and "validation (at least" in validated.output
    picture = tmp_path / "twin.png"
    replayed = CliRunner().invoke(main, ["replay", str(best_json), "--port", "twin", "--steps", "2", "--out", str(picture)])
    assert replayed.exit_code == 0, replayed.output
    assert "on the MuJoCo twin" in replayed.output and "fitness:" in replayed.output
    assert "stored episode fitness" not in replayed.output  # the stored one is the simulator's
    assert picture.stat().st_size > 0


@pytest.mark.parametrize("args", [["validate", "--body", "twin", "--workers", "2"], ["replay", "--port", "twin"]])
def test_without_mujoco_the_twin_is_one_line_naming_the_extra(best_json: Path, args: list[str],
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now fails as if it were not installed
    result = CliRunner().invoke(main, [args[0], str(best_json), *args[1:]])
    assert result.exit_code == 1
    assert result.output.count("\n") == 1 and result.output.startswith("Error: ")
    assert "'twin' extra" in result.output
