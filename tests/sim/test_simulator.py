import math

import numpy as np
import pytest

from dogbot import robot
from dogbot.sim.gait import MAX_SUBSTEP_TRAVEL, SHIPPED_GAIT, GaitModel, Motion, cycle_travel
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import ACTIONS, SENSORS

from .conftest import box_maze


def on(obs, *names):
    return {name for name, value in zip(SENSORS, obs.sensors) if value} == set(names)


@pytest.mark.parametrize("reference", [False, True])
def test_nose_first_into_wall_sets_front_sensors_and_stops_progress(exact_gait, reference):
    # Wall across the path at x = 200, robot heading +x from x = 100.
    sim = MazeSim(box_maze(walls=[(200, 0, 200, 400)]), exact_gait, reference=reference)
    obs = sim.reset(0)
    assert not any(obs.sensors)
    xs = []
    for _ in range(15):
        obs = sim.step("FORW")
        xs.append(obs.x)
    assert on(obs, "SL", "SR", "TS1")
    # The nose stops at the wall's face: centre at 200 - 1 (half wall) - 15 (half length).
    assert xs[-1] == pytest.approx(200 - 1 - robot.HALF_L, abs=0.5)
    assert xs[-1] - xs[-4] < 0.3  # no forward progress any more


@pytest.mark.parametrize("reference", [False, True])
def test_wall_on_the_right_sets_ts2_only(reference):
    # Heading +x, a wall just under the right side (y decreasing is the robot's right).
    sim = MazeSim(box_maze(walls=[(0, 100 - robot.HALF_W - 1.2, 400, 100 - robot.HALF_W - 1.2)]), reference=reference)
    obs = sim.reset(0)
    assert on(obs, "TS2")


@pytest.mark.parametrize("reference", [False, True])
def test_rear_bumper_fires_when_backing_into_wall(exact_gait, reference):
    sim = MazeSim(box_maze(walls=[(40, 0, 40, 400)]), exact_gait, reference=reference)
    sim.reset(0)
    for _ in range(8):
        obs = sim.step("BACK")
    assert on(obs, "TS3")
    assert obs.x == pytest.approx(40 + 1 + robot.HALF_L, abs=0.5)


@pytest.mark.parametrize("reference", [False, True])
def test_pushing_into_wall_at_an_angle_slides_along_it(exact_gait, reference):
    # Heading 30 degrees off the wall at x = 200: it must keep moving in +y, not stick.
    sim = MazeSim(box_maze(heading=math.radians(60), x=150, y=60, walls=[(200, 0, 200, 400)]), exact_gait, reference=reference)
    sim.reset(0)
    ys = []
    for _ in range(20):
        obs = sim.step("FORW")
        ys.append(obs.y)
    assert obs.sensors[SENSORS.index("TS1")] or obs.sensors[SENSORS.index("SR")] or obs.sensors[SENSORS.index("TS2")]
    assert ys[-1] - ys[-6] > 20  # still sliding: several cm per step along the wall
    assert obs.x < 200 - 1 - robot.HALF_W + 0.5


def test_same_seed_same_trajectory_other_seed_other_trajectory():
    def trajectory(seed):
        sim = MazeSim(box_maze(walls=[(250, 0, 250, 300)]), SHIPPED_GAIT)
        sim.reset(seed)
        actions = np.random.default_rng(99).integers(0, 4, 200)
        return [sim.step(ACTIONS[a]) for a in actions]

    assert trajectory(5) == trajectory(5)
    assert trajectory(5) != trajectory(6)


def test_obstacle_to_goal_sees_walls_between_robot_and_goal():
    from dogbot.maze.model import Goal, Maze
    from dogbot.robot import Pose

    blocked = Maze("m", "", 400, 400, ((200, 0, 200, 300),), Pose(100, 100, 0), Goal(300, 100, 20))
    clear = Maze("m", "", 400, 400, ((200, 0, 200, 50),), Pose(100, 100, 0), Goal(300, 100, 20))
    sim = MazeSim(blocked)
    sim.reset(0)
    assert sim.obstacle_to_goal()
    assert sim.distance_to_goal() == pytest.approx(200)
    sim = MazeSim(clear)
    sim.reset(0)
    assert not sim.obstacle_to_goal()


def test_goal_reached_when_centre_inside_goal_circle(exact_gait):
    from dogbot.maze.model import Goal, Maze
    from dogbot.robot import Pose

    sim = MazeSim(Maze("m", "", 400, 400, (), Pose(100, 100, 0), Goal(150, 100, 15)), exact_gait)
    sim.reset(0)
    sim.step("FORW")
    sim.step("FORW")
    assert not sim.goal_reached()  # centre at x=124: 26 cm away
    sim.step("FORW")
    assert sim.goal_reached()  # x=136: 14 cm away


@pytest.mark.parametrize("reference", [False, True])
def test_garbage_collecting_an_old_episode_does_not_touch_the_new_ones_sensors(exact_gait, reference):
    """pymunk fires `separate` when a space is freed (in reference mode every reset
    makes a new one; a discarded simulator's space too), at a moment the garbage
    collector chooses: it must not change the current sensor counts."""
    import gc

    maze = box_maze(walls=[(150, 0, 150, 400)])
    fresh = MazeSim(maze, exact_gait, reference=reference)
    fresh.reset(2)
    expected = [fresh.step("FORW") for _ in range(8)]

    reused = MazeSim(maze, exact_gait, reference=reference)
    reused.reset(1)
    for _ in range(8):
        reused.step("FORW")  # end the episode pressed against the wall: sensors touching
    assert any(reused.observe().sensors)
    gc.disable()
    try:
        reused.reset(2)
        got = [reused.step("FORW") for _ in range(4)]
        gc.collect()
        got += [reused.step("FORW") for _ in range(4)]
    finally:
        gc.enable()
    assert got == expected


@pytest.mark.parametrize("substeps", [1, 2, 8])
@pytest.mark.parametrize("action", ["FORW", "BACK", "LEFT"])
@pytest.mark.parametrize("degrees", [0, 35, 70])
def test_no_gait_the_config_accepts_passes_through_a_wall(substeps, action, degrees):
    """At the config's limit (MAX_SUBSTEP_TRAVEL a substep, the farthest any config
    may ask for), driving or spinning into a 2 cm wall leaves the robot on its side."""
    limit = MAX_SUBSTEP_TRAVEL * substeps  # what cycle_travel may reach for this many substeps
    motions = {
        "FORW": Motion(limit, 0.0),
        "BACK": Motion(-limit, 0.0),
        "LEFT": Motion(0.0, limit / robot.REACH),
        "RIGHT": Motion(0.0, -limit / robot.REACH),
    }
    gait = GaitModel(motions)
    assert cycle_travel(motions[action], gait.distribution) == pytest.approx(limit)
    # The wall is at x = 200; the robot faces it (its tail, for BACK), or stands beside it to spin.
    heading = math.radians(degrees) + (math.pi if action == "BACK" else 0.0)
    x = 200.0 - robot.HALF_W - 2.0 if action == "LEFT" else 150.0
    sim = MazeSim(box_maze(heading, x=x, y=200.0, walls=[(200.0, 0.0, 200.0, 400.0)]), gait, substeps=substeps)
    sim.reset(seed=0)
    for _ in range(25):
        obs = sim.step(action)
        assert obs.x < 200.0 - robot.HALF_W + 1.0, (obs.x, obs.y)
