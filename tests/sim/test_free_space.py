"""The closed-form free-space cycles against the reference physics (model 2's path).

The reference steps the contact solver in every cycle; the shipped simulator
skips it where ``contact_free`` says no wall can be met. These tests hold the
two together: the same arc in free space, the same cycles where a wall is near,
and no state carried from one episode into the next.
"""

import math
import random
from pathlib import Path

import numpy as np
import pytest

from dogbot.maze.loader import load_maze
from dogbot.maze.model import Goal, Maze
from dogbot.robot import Pose
from dogbot.sim import drivecalls
from dogbot.sim.freemotion import glide
from dogbot.sim.gait import SHIPPED_GAIT
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import ACTIONS, IDLE

MAZE1 = Path(__file__).resolve().parents[2] / "mazes" / "maze1.yaml"
ACTIONS_AND_STOP = (*ACTIONS, IDLE)

# Closer than the model's promise (0.1 cm, 0.001 rad): in free space the two
# differ by rounding only.
CM, RAD = 1e-6, 1e-9


def random_actions(seed: int, count: int) -> list[str]:
    rng = random.Random(seed)
    return [rng.choice(ACTIONS_AND_STOP) for _ in range(count)]


class CountingSim(MazeSim):
    """Counts the cycles taken in closed form."""

    glides = 0

    def _glide(self, *args):  # type: ignore[no-untyped-def]
        self.glides += 1
        return super()._glide(*args)


def test_the_free_space_arc_is_the_solver_s_arc():
    # The robot wanders far from the walls of a large open maze.
    maze = Maze("open", "", 1e4, 1e4, (), Pose(5e3, 5e3, 0.3), Goal(1.0, 1.0, 1.0))
    fast, reference = CountingSim(maze, SHIPPED_GAIT), MazeSim(maze, SHIPPED_GAIT, reference=True)
    for seed in range(3):
        assert fast.reset(seed) == reference.reset(seed)
        for action in random_actions(seed, 200):
            a, b = fast.step(action), reference.step(action)
            assert a.sensors == b.sensors == (False,) * 6
            assert math.hypot(a.x - b.x, a.y - b.y) < CM
            assert abs(a.heading - b.heading) < RAD
    assert fast.glides > 400  # the closed form really ran (STOP cycles do not glide)


@pytest.mark.parametrize("substeps", [1, 2, 8])
def test_glide_matches_the_solver_for_any_number_of_substeps(substeps):
    maze = Maze("open", "", 1e3, 1e3, (), Pose(500.0, 500.0, -1.0), Goal(1.0, 1.0, 1.0))
    sim = MazeSim(maze, SHIPPED_GAIT, substeps=substeps, reference=True)
    sim.reset(0)
    for length, turn in [(12.0, -0.12306), (-10.0, 0.08), (0.3, 0.2618), (5.0, 0.0)]:
        x, y = sim.body.position
        expected = glide(x, y, sim.body.angle, length, turn, substeps)
        sim._drive(length, turn)
        got = (*sim.body.position, sim.body.angle)
        assert math.hypot(got[0] - expected[0], got[1] - expected[1]) < CM
        assert abs(got[2] - expected[2]) < RAD


def test_every_cycle_judged_contact_free_is_free_in_the_reference_physics():
    """Random walks in maze 1 through the reference physics: wherever the shipped
    simulator would skip the solver, the solver's cycle is the closed-form arc and
    ends with every sensor clear; elsewhere the shipped simulator runs the solver."""

    class Checked(MazeSim):
        free = near = 0

        def _drive(self, length, turn):  # type: ignore[no-untyped-def]
            x, y = self.body.position
            heading = self.body.angle
            skipped = self.contact_free(x, y, heading, length, turn)
            super()._drive(length, turn)
            if skipped:
                self.free += 1
                gx, gy, gh = glide(x, y, heading, length, turn, self.substeps)
                bx, by = self.body.position
                assert math.hypot(bx - gx, by - gy) < CM and abs(self.body.angle - gh) < RAD
                assert not any(self._touching)
            else:
                self.near += 1

    sim = Checked(load_maze(MAZE1), SHIPPED_GAIT, reference=True)
    for seed in range(32):
        sim.reset(seed)
        for action in random_actions(seed, 80):
            sim.step(action)
    assert sim.free > 100 and sim.near > 100  # both kinds of cycle were checked


def test_near_walls_the_shipped_solver_loop_is_the_reference_bit_for_bit():
    # A corridor 40 cm wide: the robot is always within reach of a wall, so every
    # cycle goes through the solver, here through Chipmunk's C functions directly.
    corridor = Maze("corridor", "", 1000.0, 40.0, (), Pose(100.0, 20.0, 0.0), Goal(990.0, 20.0, 5.0))
    fast, reference = CountingSim(corridor, SHIPPED_GAIT), MazeSim(corridor, SHIPPED_GAIT, reference=True)
    touched = 0
    for seed in range(3):
        fast.reset(seed), reference.reset(seed)
        for action in random_actions(seed + 10, 120):
            a = fast.step(action)
            assert a == reference.step(action)
            touched += any(a.sensors)
    assert fast.glides == 0
    assert touched > 50  # walls were met


def test_shipped_and_reference_episodes_agree_in_maze_1():
    """Whole episodes: the shipped simulator starts each contact from the
    closed-form pose, which differs from the solver's by rounding; a jammed
    corner may amplify that, but the episodes stay the same episodes."""
    maze = load_maze(MAZE1)
    fast, reference = MazeSim(maze, SHIPPED_GAIT), MazeSim(maze, SHIPPED_GAIT, reference=True)
    same_sensors = close = 0
    episodes = 20
    for seed in range(episodes):
        a_obs, b_obs = [fast.reset(seed)], [reference.reset(seed)]
        for action in random_actions(seed + 100, 100):
            a_obs.append(fast.step(action))
            b_obs.append(reference.step(action))
        same_sensors += [o.sensors for o in a_obs] == [o.sensors for o in b_obs]
        close += math.hypot(a_obs[-1].x - b_obs[-1].x, a_obs[-1].y - b_obs[-1].y) < 0.1
    assert same_sensors >= episodes - 2
    assert close >= episodes - 2


@pytest.mark.parametrize("internals", [True, False])
def test_a_long_used_simulator_gives_the_trajectories_of_fresh_ones(internals, monkeypatch):
    """Resets put the robot back in a space built once: nothing of an episode may
    reach the next, or results would depend on which worker ran what before.
    (Without pymunk's internals the bodies cannot be cleared and are made anew.)"""
    if not internals:
        monkeypatch.setattr(drivecalls, "_chipmunk", None)
    maze = load_maze(MAZE1)
    used = MazeSim(maze, SHIPPED_GAIT)
    for seed in range(8):  # a history of episodes ending against walls
        used.reset(seed + 50)
        for action in random_actions(seed + 50, 60):
            used.step(action)
    for seed in range(6):
        fresh = MazeSim(maze, SHIPPED_GAIT)
        actions = random_actions(seed, 80)
        assert used.reset(seed) == fresh.reset(seed)
        assert [used.step(a) for a in actions] == [fresh.step(a) for a in actions]


@pytest.mark.parametrize("reference", [False, True])
def test_forward_gait_statistics_over_2000_steps_match_the_configured_means(reference):
    maze = Maze("open", "", 1e5, 1e5, (), Pose(5e4, 5e4, 0.0), Goal(1.0, 1.0, 1.0))
    sim = MazeSim(maze, SHIPPED_GAIT, reference=reference)
    obs = sim.reset(123)
    turns, lengths = [], []
    for _ in range(2000):
        new = sim.step("FORW")
        turns.append(new.heading - obs.heading)
        lengths.append(math.hypot(new.x - obs.x, new.y - obs.y))
        obs = new
    forw = SHIPPED_GAIT.motions["FORW"]
    assert forw.turn == pytest.approx(-0.12306, abs=0.0005)  # the twin's, trimmed to the paper's drift
    assert np.mean(turns) == pytest.approx(forw.turn, rel=0.05)
    assert np.mean(lengths) == pytest.approx(forw.step, rel=0.05)
    assert np.std(turns) == pytest.approx(forw.turn_sd, rel=0.15)  # the spread is really drawn


def test_without_pymunk_internals_the_public_api_serves(monkeypatch):
    monkeypatch.setattr(drivecalls, "_chipmunk", None)
    corridor = Maze("corridor", "", 1000.0, 40.0, (), Pose(100.0, 20.0, 0.0), Goal(990.0, 20.0, 5.0))
    plain, reference = MazeSim(corridor, SHIPPED_GAIT), MazeSim(corridor, SHIPPED_GAIT, reference=True)
    assert plain._drive_calls.step is reference._drive_calls.step
    plain.reset(1), reference.reset(1)
    actions = random_actions(1, 40)
    assert [plain.step(a) for a in actions] == [reference.step(a) for a in actions]
