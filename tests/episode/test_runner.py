"""The episode runner's stop conditions and the paper's fitness, on scripted bodies."""

import math

import pytest

from dogbot.episode.fitness import FitnessWeights, paper_fitness
from dogbot.episode.runner import EpisodeLimits, EpisodeResult, run_episode
from dogbot.robot import Observation

NO_TOUCH = (False,) * 6


class ScriptedBody:
    """A body whose distance to the goal follows a script, one entry per step."""

    def __init__(self, distances, goal_at=None, obstacle=False):
        self.distances = distances
        self.goal_at = goal_at
        self.obstacle = obstacle
        self.halted = 0
        self.t = 0

    def reset(self, seed=None):
        self.t = 0
        return Observation(NO_TOUCH, 0.0, 0.0, 0.0)

    def step(self, action):
        self.t += 1
        return Observation(NO_TOUCH, float(self.t), 0.0, 0.0)

    def halt(self):
        self.halted += 1

    def distance_to_goal(self):
        return self.distances[min(self.t, len(self.distances) - 1)]

    def goal_reached(self):
        return self.goal_at is not None and self.t >= self.goal_at

    def obstacle_to_goal(self):
        return self.obstacle


def judged(controller, body, limits=EpisodeLimits()):
    """An episode on a scripted body that is its own referee, as the simulator is."""
    return run_episode(controller, body, limits, referee=body)


class Cycle:
    def __init__(self, actions):
        self.actions = actions
        self.i = 0

    def reset(self):
        self.i = 0

    def __call__(self, sensors):
        action = self.actions[self.i % len(self.actions)]
        self.i += 1
        return action


def test_time_limit_ends_at_max_steps():
    body = ScriptedBody([100.0])
    result = judged(Cycle(["FORW", "LEFT"]), body, EpisodeLimits(max_steps=37, dead_repeats=50))
    assert (result.time, result.stop_reason, result.is_killed, result.is_goal) == (37, "time", False, False)
    assert len(result.trajectory) == 37
    assert body.halted == 1


def test_dead_condition_fires_on_the_first_repeat_beyond_the_limit():
    # FORW chosen 51 times in a row: killed after step 51, not 50.
    result = judged(Cycle(["FORW"]), ScriptedBody([100.0]), EpisodeLimits(max_steps=100, dead_repeats=50))
    assert (result.time, result.stop_reason, result.is_killed) == (51, "dead", True)


def test_dead_counter_restarts_when_the_action_changes():
    actions = ["FORW"] * 50 + ["LEFT"] + ["FORW"] * 49
    result = judged(Cycle(actions), ScriptedBody([100.0]), EpisodeLimits(max_steps=100, dead_repeats=50))
    assert (result.time, result.stop_reason) == (100, "time")


def test_success_ends_the_episode_at_the_step_the_goal_is_reached():
    distances = [50.0, 40.0, 30.0, 5.0, 1.0]
    result = judged(Cycle(["FORW"]), ScriptedBody(distances, goal_at=3), EpisodeLimits())
    assert (result.time, result.stop_reason, result.is_goal) == (3, "goal", True)
    assert result.min_distance == 5.0


def test_min_distance_is_over_the_whole_episode_including_the_start():
    distances = [20.0, 30.0, 40.0, 35.0]
    result = judged(Cycle(["FORW", "BACK"]), ScriptedBody(distances), EpisodeLimits(max_steps=3))
    assert result.min_distance == 20.0


def test_halt_runs_even_when_the_controller_raises():
    class Broken:
        def reset(self):
            pass

        def __call__(self, sensors):
            raise RuntimeError("boom")

    body = ScriptedBody([1.0])
    with pytest.raises(RuntimeError):
        judged(Broken(), body)
    assert body.halted == 1


def test_without_a_referee_the_goal_is_unknown_and_never_ends_the_episode():
    body = ScriptedBody([5.0], goal_at=1, obstacle=True)  # would be at the goal after one step
    result = run_episode(Cycle(["FORW", "LEFT"]), body, EpisodeLimits(max_steps=7), referee=None)
    assert result.stop_reason == "time" and result.time == 7
    assert math.isnan(result.min_distance) and not result.is_goal and not result.has_obstacle
    assert body.halted == 1


def _result(**kw):
    obs = Observation(NO_TOUCH, 0.0, 0.0, 0.0)
    base = dict(time=0, is_goal=False, min_distance=0.0, has_obstacle=False, is_killed=False,
                stop_reason="time", start=obs, final=obs)
    base.update(kw)
    return EpisodeResult(**base)


def test_paper_fitness_hand_computed():
    # 20000 + 200000 - 3.5*1000 - (+1)*50000 - 0 - 42*1000
    goal = _result(time=42, is_goal=True, min_distance=3.5, has_obstacle=False)
    assert paper_fitness(goal) == 20000 + 200000 - 3500 - 50000 - 42000
    # killed behind a wall: 20000 - 80000 + 50000 - 100000 - 51000
    dead = _result(time=51, min_distance=80.0, has_obstacle=True, is_killed=True)
    assert paper_fitness(dead) == 20000 - 80000 + 50000 - 100000 - 51000


def test_obstacle_weight_sign_can_be_flipped():
    behind = _result(time=10, min_distance=10.0, has_obstacle=True)
    paper = paper_fitness(behind)
    flipped = paper_fitness(behind, FitnessWeights(obstacle=-50000.0))
    assert paper - flipped == 100000


def test_an_episode_stepped_by_hand_ends_where_the_runner_ends():
    # The Gymnasium environment steps Episode itself: same stops, same result.
    from dogbot.episode.runner import Episode

    cases = [(["FORW"], [100.0], None), (["FORW"] * 50 + ["LEFT"] + ["FORW"] * 60, [100.0], None),
             (["FORW", "BACK"], [50.0, 40.0, 30.0, 5.0], 3)]
    for actions, distances, goal_at in cases:
        limits = EpisodeLimits(max_steps=100, dead_repeats=50)
        expected = judged(Cycle(actions), ScriptedBody(distances, goal_at), limits)
        body = ScriptedBody(distances, goal_at)
        episode = Episode(body, limits, referee=body)
        episode.begin(0)
        script = Cycle(actions)
        while episode.stop_reason is None:
            episode.step(script(None))
        got = episode.result()
        assert (got.time, got.stop_reason, got.min_distance) == (expected.time, expected.stop_reason, expected.min_distance)
        assert got.trajectory == expected.trajectory
