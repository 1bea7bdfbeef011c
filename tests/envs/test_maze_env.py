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
from dogbot.maze.family import MazeFamily  # noqa: E402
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


def assert_steps_as_runner(env, experiment_of, seeds, rng) -> set:
    """Random action sequences in ``env`` against ``experiment_of(info).run``, step for step;
    the stop reasons seen."""
    endings = set()
    for seed in seeds:
        actions = random_actions(rng)
        experiment = experiment_of(env.reset(seed=seed)[1])
        result = experiment.run(Script([ACTIONS[a] for a in actions]), seed)  # may step env's own body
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
    return endings


@pytest.mark.parametrize("config", ["maze1", "maze3", "maze2-randomized"])  # Euclidean, geodesic, randomised gait
def test_the_environment_steps_exactly_as_the_runner_for_random_actions(config):
    env = gymnasium.make(ENV_ID, config=config)
    experiment = env.unwrapped.experiment
    endings = assert_steps_as_runner(env, lambda info: experiment, range(12), np.random.default_rng(7))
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


# -- maze families: every reset draws a maze -----------------------------------

SMALL_FAMILY = {"cols": 3, "rows": [3, 4], "train": [0, 99], "test": [100, 199]}  # no solvable filter: fast draws


def family_config(maze=None, **episode):
    """The generalist config (geodesic fitness; its own family has a solvable filter), optionally
    with another family and other episode settings."""
    from dogbot.envs.maze_env import config_for

    config = config_for(maze, config="generalist")
    return config.model_copy(update={"episode": config.episode.model_copy(update=episode)})


def test_a_family_environment_passes_gymnasiums_checker():
    check_env(gymnasium.make(ENV_ID, config="generalist").unwrapped, skip_render_check=True)
    check_env(gymnasium.make(ENV_ID, maze=SMALL_FAMILY, config="maze1", split="test", render_mode="rgb_array").unwrapped)


def test_a_reset_seed_gives_the_family_maze_evolution_would_draw_and_the_same_episode():
    from gymnasium.utils.seeding import np_random

    from dogbot.evolve.family import draw_seeds

    config = family_config()
    envs = MazeEnv(config=config), MazeEnv(config=config)
    actions = random_actions(np.random.default_rng(5), 60)
    drawn = set()
    for seed in (0, 1, 2, 0):
        infos = [env.reset(seed=seed)[1] for env in envs]
        assert infos[0]["maze_seed"] == infos[1]["maze_seed"] == draw_seeds(config, np_random(seed)[0], 1)[0]
        assert infos[0]["maze"] == f"gen-{config.family.parameters(infos[0]['maze_seed']).cols}x" \
            f"{config.family.parameters(infos[0]['maze_seed']).rows}-s{infos[0]['maze_seed']}"
        drawn.add(infos[0]["maze_seed"])
        paths = [[env.step(a)[4]["pose"] for a in actions] for env in envs]
        assert paths[0] == paths[1]
    assert len(drawn) == 3  # the seed, not the reset's count, picks the maze
    first = envs[0].experiment  # seed 0's maze, last reset
    envs[0].reset(seed=1)
    envs[0].reset(seed=0)
    assert envs[0].experiment is first  # the maze's experiment (and body) kept, not built again


def test_train_and_test_splits_draw_from_their_own_ranges():
    draws = {}
    for split in ("train", "test"):
        env = MazeEnv(maze=SMALL_FAMILY, split=split)
        env.reset(seed=0)
        draws[split] = {env.reset()[1]["maze_seed"] for _ in range(30)}  # unseeded: the stream goes on
    family = MazeFamily.model_validate(SMALL_FAMILY)
    assert draws["train"] <= set(range(0, 100)) and len(draws["train"]) > 5
    assert draws["test"] <= set(range(100, 200)) and len(draws["test"]) > 5
    assert all(family.split_of(s) == split for split in draws for s in draws[split])  # by layout, not only range
    assert not {family.layout_key(s) for s in draws["train"]} & {family.layout_key(s) for s in draws["test"]}
    with pytest.raises(ValueError, match="not a maze the family keeps in its test range"):
        MazeEnv(maze=SMALL_FAMILY, split="test").reset(options={"maze_seed": 3})
    train_layout = next(s for s in range(100, 200) if family.split_of(s) == "train")
    with pytest.raises(ValueError, match="with a test layout"):  # in the range, but a training layout
        MazeEnv(maze=SMALL_FAMILY, split="test").reset(options={"maze_seed": train_layout})
    test_layout = next(s for s in range(100, 200) if family.split_of(s) == "test")
    assert MazeEnv(maze=SMALL_FAMILY, split="test").reset(options={"maze_seed": test_layout})[1]["maze_seed"] == test_layout
    with pytest.raises(ValueError, match="split='test' needs a maze family"):
        MazeEnv(maze="maze1", split="test")


def test_a_family_environment_steps_exactly_as_the_runner_in_the_drawn_maze():
    from dogbot.experiment import Experiment

    config = family_config(SMALL_FAMILY, steps_per_metre=15)  # short limits, one per maze: "time" endings come
    env = MazeEnv(config=config)
    limits = {}

    def fresh_experiment(info):  # built apart from the environment's own cache
        experiment = Experiment.from_config(config.with_drawn([info["maze_seed"]]))
        limits[info["maze_seed"]] = experiment.limits().max_steps
        return experiment

    endings = assert_steps_as_runner(env, fresh_experiment, range(8), np.random.default_rng(11))
    assert "time" in endings and len(set(limits.values())) > 1  # each maze its own step limit


def _poses(env, actions) -> list:
    """The poses of an episode already reset, one per action until it ends."""
    poses = []
    for action in actions:
        _, _, terminated, truncated, info = env.step(action)
        poses.append(info["pose"])
        if terminated or truncated:
            break
    return poses


def test_environments_made_from_one_experiment_walk_robots_of_their_own():
    """Stepped in turn, as a vectorised environment steps its copies, two environments of one
    experiment walk what each walks alone: they must not share the experiment's body."""
    experiment = experiment_for(config="maze1")
    rng = np.random.default_rng(3)
    plans = {5: random_actions(rng, 40), 6: random_actions(rng, 40)}
    alone = {}
    for seed, actions in plans.items():
        env = MazeEnv(experiment=experiment)
        env.reset(seed=seed)
        alone[seed] = _poses(env, actions)
    envs = {seed: MazeEnv(experiment=experiment) for seed in plans}
    for seed, env in envs.items():
        env.reset(seed=seed)
    together: dict[int, list] = {seed: [] for seed in plans}
    done = dict.fromkeys(plans, False)
    for i in range(40):
        for seed, env in envs.items():
            if not done[seed]:
                _, _, terminated, truncated, info = env.step(plans[seed][i])
                together[seed].append(info["pose"])
                done[seed] = terminated or truncated
    assert together == alone
    assert alone[5] != alone[6]


def test_mazes_in_turn_gives_each_reset_without_a_maze_the_next_one():
    from dogbot.envs import MazesInTurn

    env = MazesInTurn(MazeEnv(config="all-mazes"), 3, first=1)
    names = [m.name for m in env.unwrapped.experiment.mazes]
    assert len(set(names)) == 3
    drawn = [env.reset(seed=s)[1]["maze"] for s in range(4)]
    assert drawn == [names[1], names[2], names[0], names[1]]
    assert env.reset(seed=0, options={"maze": 0})[1]["maze"] == names[0]  # named: used, the turn kept
    assert env.reset(seed=0)[1]["maze"] == names[2]


@pytest.mark.parametrize("action", [-1, 4, 2.7, np.array([1]), "FORW"])
def test_an_action_outside_the_space_is_refused_not_reinterpreted(action):
    env = MazeEnv(maze="maze1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action .* is not one of 4 \(FORW, BACK, LEFT, RIGHT = 0-3\)$"):
        env.step(action)
    env.step(np.int64(2))  # numpy's integers are actions, as Discrete.sample() gives them


@pytest.mark.parametrize("options, says", [
    ({"maze": 1.9}, r"options\['maze'\]: 1.9 is not a maze's index"),
    ({"maze": None}, r"options\['maze'\]: None is not a maze's index"),
    ({"maze_seed": 5}, r"options\['maze_seed'\]: only a maze family's environment draws mazes by seed"),
])
def test_a_reset_option_that_names_no_maze_is_refused(options, says):
    with pytest.raises(ValueError, match=says):
        MazeEnv(maze="maze1").reset(seed=0, options=options)
