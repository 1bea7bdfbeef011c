"""The Gymnasium environment: the checker, and episodes equal to the runner's step for step."""

from __future__ import annotations

import math

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason="the gym extra is not installed (pip install 'dogbot[gym]')")

from gymnasium.error import ResetNeeded  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

import dogbot.envs  # noqa: E402,F401  (registers dogbot/Maze-v0)
from dogbot.envs import ENV_ID, MazeEnv, experiment_for  # noqa: E402
from dogbot.errors import ConfigError  # noqa: E402
from dogbot.vocabulary import ACTIONS  # noqa: E402


class Script:
    """A controller that plays a fixed action sequence, whatever it senses."""

    def __init__(self, actions):
        self.actions = actions
        self.i = 0

    def reset(self):
        self.i = 0

    def __call__(self, sensors):
        action = self.actions[self.i]
        self.i += 1
        return action


def random_actions(rng: np.random.Generator, n: int = 200) -> list[int]:
    """Runs of one action (so the dead rule and contacts both happen), then single picks."""
    actions: list[int] = []
    while len(actions) < n:
        actions += [int(rng.integers(4))] * int(rng.choice([1, 2, 5, 60], p=[0.4, 0.3, 0.28, 0.02]))
    return actions[:n]


def test_the_environment_passes_gymnasiums_checker():
    check_env(MazeEnv(maze="maze1"), skip_render_check=True)
    check_env(gymnasium.make(ENV_ID, maze="maze1", render_mode="rgb_array").unwrapped)


@pytest.mark.parametrize("config", ["maze1", "maze3", "maze2-randomized"])  # Euclidean, geodesic, randomised gait
def test_the_environment_steps_exactly_as_the_runner_for_random_actions(config):
    env = gymnasium.make(ENV_ID, config=config)
    experiment = env.unwrapped.experiment
    rng = np.random.default_rng(7)
    endings = set()
    for seed in range(12):
        actions = random_actions(rng)
        result = experiment.run(Script([ACTIONS[a] for a in actions]), seed)
        observation, info = env.reset(seed=seed)
        assert tuple(bool(s) for s in observation) == result.start.sensors
        total, steps = 0.0, 0
        for step, action in zip(result.trajectory, actions):
            observation, reward, terminated, truncated, info = env.step(action)
            total += reward
            steps += 1
            after = step.after
            assert tuple(bool(s) for s in observation) == after.sensors
            assert info["pose"] == (after.x, after.y, after.heading)
            if terminated or truncated:
                break
        assert steps == result.time and info["stop_reason"] == result.stop_reason
        assert (terminated, truncated) == (result.stop_reason in ("goal", "dead"), result.stop_reason == "time")
        assert total == info["fitness"] == experiment.fitness(result)
        assert info["terms"] == result.terms()
        endings.add(result.stop_reason)
    assert {"dead", "time"} <= endings  # both ways of ending were compared


def test_a_reacting_policy_reaches_the_goal_as_in_the_runner():
    from dogbot.evolve.reference import WALL_FOLLOWER, program_key
    from dogbot.gp.controller import controller_for

    env = MazeEnv(config="maze1")
    policy = controller_for(program_key(WALL_FOLLOWER))
    reasons = []
    for seed in range(4):
        result = env.experiment.run(policy, seed)
        observation, _ = env.reset(seed=seed)
        done, total = False, 0.0
        while not done:
            action = ACTIONS.index(policy(tuple(bool(s) for s in observation)))
            observation, reward, terminated, truncated, info = env.step(action)
            total += reward
            done = terminated or truncated
        assert (info["stop_reason"], info["steps"], total) == (result.stop_reason, result.time, env.experiment.fitness(result))
        reasons.append(result.stop_reason)
    assert "goal" in reasons


def test_the_shaped_reward_adds_the_progress_towards_the_goal():
    plain, shaped = MazeEnv(maze="maze1"), MazeEnv(maze="maze1", reward="shaped", reward_scale=1e-3)
    actions = random_actions(np.random.default_rng(3))
    for env in (plain, shaped):
        env.reset(seed=11)
    first = shaped.reset(seed=11)[1]["distance_to_goal"]
    totals = [0.0, 0.0]
    for action in actions:
        for i, env in enumerate((plain, shaped)):
            _, reward, terminated, truncated, info = env.step(action)
            totals[i] += reward
        if terminated or truncated:
            break
    weight = plain.experiment.config.fitness.distance
    assert totals[1] == pytest.approx((totals[0] + weight * (first - info["distance_to_goal"])) * 1e-3)


def test_an_unseeded_reset_continues_the_seeded_stream():
    def episodes(env):
        env.reset(seed=5)
        seeds = [env.reset()[1]["noise_seed"] for _ in range(4)]
        return seeds, [env.step(0)[4]["pose"] for _ in range(3)]

    assert episodes(MazeEnv(maze="maze1")) == episodes(MazeEnv(maze="maze1"))


def test_frames_show_the_robot_moving():
    env = MazeEnv(maze="maze1", render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for _ in range(5):
        env.step(0)
    later = env.render()
    assert first.shape == later.shape and first.shape[2] == 3 and first.dtype == np.uint8
    assert (first != later).any()


def test_a_finished_episode_needs_a_reset():
    env = MazeEnv(maze="maze1")
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(0)  # FORW only: dead after 51 steps, if nothing sooner
        done = terminated or truncated
    with pytest.raises(ResetNeeded):
        env.step(0)


def test_mazes_and_configs_by_name_or_path(tmp_path):
    from dogbot.resources import shipped

    by_name = experiment_for(maze="maze2")
    by_path = experiment_for(maze=shipped("mazes") / "maze2.yaml")
    assert by_name.maze.sha256 == by_path.maze.sha256
    assert by_name.config.fitness.distance_metric == "euclidean"  # the paper's settings by default
    assert experiment_for(maze="maze2", config="maze3").config.fitness.distance_metric == "geodesic"
    assert experiment_for().config.name == "maze1"
    with pytest.raises(ConfigError, match="no shipped maze of that name"):
        experiment_for(maze="maze9")
    assert math.isfinite(MazeEnv(maze="maze3").reset(seed=0)[1]["distance_to_goal"])
