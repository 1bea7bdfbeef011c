"""The Gymnasium environment: the robot in a maze, one gait cycle per step."""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import gymnasium as gym
import numpy as np
import pydantic
from gymnasium import spaces
from gymnasium.error import ResetNeeded

from dogbot.config import ExperimentConfig, load_config
from dogbot.episode.runner import Episode
from dogbot.errors import ConfigError
from dogbot.evolve.family import draw_seeds, in_split
from dogbot.experiment import Experiment
from dogbot.maze.family import MazeFamily
from dogbot.resources import resolve_config, resolve_maze
from dogbot.robot import Pose
from dogbot.validation import config_error_from
from dogbot.vocabulary import ACTIONS

Reward = Literal["fitness", "shaped"]
REWARDS: tuple[str, ...] = ("fitness", "shaped")
Split = Literal["train", "test"]
SPLITS: tuple[str, ...] = ("train", "test")
SEED_RANGE = 2**32  # an unseeded reset draws the episode's noise seed below this
MAZE_CACHE = 64  # a family's mazes whose experiment (and so body) an environment keeps built

MazeArg = str | Path | MazeFamily | Mapping[str, Any] | None


def _family_of(maze: MazeFamily | Mapping[str, Any]) -> MazeFamily:
    """A maze family given as the model or as the mapping a config's ``maze:`` holds."""
    if isinstance(maze, MazeFamily):
        return maze
    try:
        return MazeFamily.model_validate(dict(maze))
    except pydantic.ValidationError as error:
        raise config_error_from(error, "maze=") from None


def _maze_value(maze: str | Path | MazeFamily | Mapping[str, Any]) -> str | MazeFamily:
    return str(resolve_maze(maze)) if isinstance(maze, (str, Path)) else _family_of(maze)


def config_for(maze: MazeArg = None, config: str | Path | ExperimentConfig | None = None) -> ExperimentConfig:
    """The config an environment runs: ``config`` (a file, a shipped config's name, or a
    config; default: every default of the schema, the paper's settings) with ``maze`` (a file,
    a shipped maze's name, or a maze family) in place of its own. Neither given: the shipped
    maze1 config."""
    if config is None and maze is None:
        config = "maze1"
    if isinstance(config, ExperimentConfig):
        resolved = config
    elif config is not None:
        resolved = load_config(resolve_config(config))
    else:
        return ExperimentConfig(maze=_maze_value(maze))  # type: ignore[arg-type]
    if maze is not None:
        resolved = resolved.model_copy(update={"maze": _maze_value(maze), "maze_sha256": None})
    return resolved


def experiment_for(maze: MazeArg = None, config: str | Path | ExperimentConfig | None = None) -> Experiment:
    """The experiment of ``config_for(maze, config)``; a maze family has none of its own
    (each reset of the environment draws one of its mazes)."""
    resolved = config_for(maze, config)
    if resolved.family is not None and not resolved.family.drawn:
        raise ConfigError("a maze family stands for no one maze: MazeEnv draws one per reset",
                          source=str(config) if config is not None else None, key="maze")
    return Experiment.from_config(resolved, source=str(config) if config is not None else None)


class MazeEnv(gym.Env[np.ndarray, int]):
    """
    ## Description

    dogbot's robot, a 30 x 23 cm chassis on a 35 x 28 cm footprint with six touch sensors, in one of its mazes, as the
    episode runner runs it: every step is one gait cycle of a behaviour, with the
    config's gait noise (``robot.gait``, ``robot.randomize``), and every episode ends
    by the runner's own rules (``dogbot.episode.runner.Episode``). For the same seed
    and actions the trajectory equals ``Experiment.run``'s, step for step.

    ## Action Space

    ``Discrete(4)``, in the order of ``dogbot.vocabulary.ACTIONS``:
    0 FORW, 1 BACK, 2 LEFT, 3 RIGHT.

    ## Observation Space

    ``MultiBinary(6)``: the sensors in the order of ``dogbot.vocabulary.SENSORS``,
    1 = touching: SL, SR (the front feelers), TS1, TS2, TS3, TS4 (the front, right,
    rear and left bumper bars). Nothing else: the robot does not know its pose,
    so a policy over the observation is a 64-entry table, a strict program.

    ## Rewards

    ``reward="fitness"`` (the default): 0 on every step but the last, which pays
    the paper's fitness of the whole episode with the config's weights
    (``dogbot.episode.fitness``): 20000 + 200000 isGoal - 1000 minDistance
    - 50000 (-1)^hasObstacle - 100000 iskilled - 1000 Time, distances in cm.

    ``reward="shaped"``: the same, plus on every step the progress towards the
    goal, ``fitness.distance`` x (distance before - distance after), the distance
    as the fitness measures it (Euclidean, or geodesic when the config says so).
    A potential-based term: its sum over an episode is fixed by the first and
    last distance alone.

    ``reward_scale`` multiplies every reward (1e-5 brings the fitness near 1).

    ## Starting State

    The maze's start pose. ``reset(seed=s)`` gives the episode ``Experiment.run``
    runs with noise seed ``s``; ``reset()`` draws the next seed from the
    environment's generator (seeded by the last seeded reset).
    ``options={"maze": i}`` picks maze ``i`` of a multi-maze config.

    A maze family (a config whose ``maze:`` is one, such as the shipped
    "generalist", or ``maze=`` a family) has no maze of its own: every reset
    draws one, uniformly from the family's ``maze.train`` seeds (``split="test"``:
    its ``maze.test`` seeds, which evolution never trains on), keeping only the
    layouts the family keeps (its ``solvable`` filter) of the split's own layouts (a family
    splits train and test by layout), by evolution's own draw
    (``dogbot.evolve.family.draw_seeds``). The draw comes from the environment's
    generator, before the noise seed: ``reset(seed=s)`` gives the same maze and
    the same noise every time, the episode ``Experiment.run`` runs in that maze
    with seed ``s``. ``options={"maze_seed": m}`` picks maze ``m`` of the split
    instead (say, the test mazes validation runs in,
    ``dogbot.evolve.family.held_out_seeds``). Each maze has its own step limit
    (``episode.steps_per_metre``). The last 64 mazes' simulators are kept built,
    so a reset into one of them is as cheap as into a maze file.

    ## Episode End

    1. Termination: the goal is reached.
    2. Termination: the dead rule, the same action more than
       ``episode.dead_repeats`` (50) times in a row.
    3. Truncation: ``episode.max_steps`` (100) steps.

    ``info`` carries ``pose`` (x, y in cm, heading in radians, not wrapped),
    ``distance_to_goal`` (cm), ``steps``, ``stop_reason`` (None while the episode
    goes on, then "goal", "dead" or "time"), ``noise_seed``, ``maze`` (the maze's
    name) and ``maze_seed`` (a family's maze, else None) and, at the end,
    ``fitness`` and ``terms`` (the paper's fitness variables).

    ## Arguments

    ``gymnasium.make("dogbot/Maze-v0", maze=..., config=..., split="train",
    reward="fitness", reward_scale=1.0, render_mode=None | "rgb_array")``:
    ``maze`` a maze file, a shipped maze's name ("maze1"), or a maze family (a
    ``MazeFamily``, or the mapping a config's ``maze:`` holds); ``config`` a
    config file or a shipped config's name (default: the paper's settings), a
    family config ("generalist") making the environment a family's; neither: the
    shipped maze1 config. ``split`` ("train" or "test") only for a family.
    ``experiment=`` gives an ``Experiment`` directly (its mazes fixed); the environment runs
    its episodes on bodies of its own, so several environments may share one experiment.
    ``render()`` returns a top-down RGB frame: the maze, the path so far, the robot.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 5}

    def __init__(
        self,
        maze: MazeArg = None,
        config: str | Path | ExperimentConfig | None = None,
        *,
        split: Split = "train",
        reward: Reward = "fitness",
        reward_scale: float = 1.0,
        render_mode: str | None = None,
        experiment: Experiment | None = None,
    ):
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {', '.join(REWARDS)}, got {reward!r}")
        if split not in SPLITS:
            raise ValueError(f"split must be one of {', '.join(SPLITS)}, got {split!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.config = experiment.config if experiment is not None else config_for(maze, config)
        self.family = self.config.family if experiment is None else None
        if self.family is None and split != "train":
            raise ValueError("split='test' needs a maze family (a config whose maze: is one, or maze=<family>)")
        self.split = split
        # One experiment, and so one body, per maze: a family's are built on first draw and kept
        # for the last MAZE_CACHE mazes, so a reset into a maze seen before costs no building.
        self._family_experiment = lru_cache(maxsize=MAZE_CACHE)(self._build_experiment)
        self.experiment: Experiment | None = None  # a family's: the current episode's maze
        if self.family is None:
            self.experiment = experiment.detached() if experiment is not None else experiment_for(maze, config)
        self.reward_mode = reward
        self.reward_scale = float(reward_scale)
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(len(ACTIONS))
        self.observation_space = spaces.MultiBinary(6)
        self._episode: Episode | None = None
        self._maze = 0
        self.maze_seed: int | None = None
        self._distance = 0.0
        self._renderer: Any = None

    # -- the Gymnasium API ---------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = options or {}
        maze = options.get("maze", 0)
        if not isinstance(maze, (int, np.integer)) or isinstance(maze, bool):  # 1.9 is no maze, nor is None
            raise ValueError(f"options['maze']: {maze!r} is not a maze's index (a whole number)")
        maze = int(maze)
        if "maze_seed" in options and self.family is None:
            raise ValueError("options['maze_seed']: only a maze family's environment draws mazes by seed")
        if self.family is not None:
            # The maze first, then the noise, both from the generator a seed resets.
            self.maze_seed = self._maze_seed(options.get("maze_seed"))
            self.experiment = self._family_experiment(self.maze_seed)
        experiment = self.experiment
        assert experiment is not None
        noise_seed = seed if seed is not None else int(self.np_random.integers(SEED_RANGE))
        if not 0 <= maze < len(experiment.mazes):
            raise ValueError(f"options['maze']: {maze} is not a maze of this config (0-{len(experiment.mazes) - 1})")
        self._halt()
        self._maze = maze
        self.noise_seed = noise_seed
        self._episode = experiment.episode(noise_seed, maze=maze, record=self.render_mode is not None)
        self._distance = self._referee_distance()
        return self._observe(), self._info()

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        episode = self._episode
        if episode is None or episode.stop_reason is not None:
            raise ResetNeeded("call reset() before step(): the episode is over or has not begun")
        if not self.action_space.contains(action):  # -1 would index RIGHT, 2.7 LEFT
            raise ValueError(f"action {action!r} is not one of {len(ACTIONS)} ({', '.join(ACTIONS)} = 0-{len(ACTIONS) - 1})")
        episode.step(ACTIONS[int(action)])
        reward = 0.0
        distance = self._referee_distance()
        if self.reward_mode == "shaped":
            reward += self.config.fitness.distance * (self._distance - distance)
        self._distance = distance
        info = self._info()
        reason = episode.stop_reason
        if reason is not None:
            episode.body.halt()  # as the runner does on every way out
            result = episode.result()
            fitness = self.experiment.fitness(result)  # type: ignore[union-attr]
            reward += fitness
            info.update(fitness=fitness, terms=result.terms())
        return self._observe(), reward * self.reward_scale, reason in ("goal", "dead"), reason == "time", info

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        if self.render_mode is None:
            gym.logger.warn("render() without a render_mode: make the environment with render_mode='rgb_array'")
            return None
        if self._episode is None:
            raise ResetNeeded("call reset() before render()")
        from dogbot.viz.frames import FrameRenderer  # matplotlib only for those who render

        maze = self.experiment.mazes[self._maze]  # type: ignore[union-attr]
        if self._renderer is None or self._renderer.maze is not maze:
            self._renderer = FrameRenderer(maze)
        episode = self._episode
        observations = [episode.start, *(s.after for s in episode.trajectory)]
        poses = [Pose(o.x, o.y, o.heading) for o in observations]
        title = f"{maze.name}: step {episode.time}" + (f", {episode.stop_reason}" if episode.stop_reason else "")
        return self._renderer.frame(poses, [o.sensors for o in observations], title)  # type: ignore[no-any-return]

    def close(self) -> None:
        self._halt()
        self._renderer = None

    # -- helpers ---------------------------------------------------------------
    def _build_experiment(self, maze_seed: int) -> Experiment:
        return Experiment.from_config(self.config.with_drawn([maze_seed]))

    def _maze_seed(self, chosen: Any) -> int:
        """The maze of this reset: drawn from the split's range as evolution draws (the family's
        solvable filter applied), or ``options["maze_seed"]``, which must be one of the split's."""
        family = self.family
        assert family is not None
        if chosen is None:
            return draw_seeds(self.config, self.np_random, 1, self.split)[0]
        first, last = family.seeds(self.split)
        whole = isinstance(chosen, (int, np.integer)) and not isinstance(chosen, bool)
        if not (whole and first <= chosen <= last and in_split(self.config, int(chosen), self.split)):
            raise ValueError(f"options['maze_seed']: {chosen!r} is not a maze the family keeps in its "
                             f"{self.split} range ({first}-{last}) with a {self.split} layout")
        return int(chosen)

    def _halt(self) -> None:
        if self._episode is not None and self._episode.stop_reason is None:
            self._episode.body.halt()

    def _referee_distance(self) -> float:
        referee = self._episode.referee  # type: ignore[union-attr]
        return referee.distance_to_goal()  # type: ignore[union-attr]

    def _observe(self) -> np.ndarray:
        return np.array(self._episode.observation.sensors, dtype=np.int8)  # type: ignore[union-attr]

    def _info(self) -> dict[str, Any]:
        episode = self._episode
        o = episode.observation  # type: ignore[union-attr]
        return {"pose": (o.x, o.y, o.heading), "distance_to_goal": self._distance, "steps": episode.time,  # type: ignore[union-attr]
                "stop_reason": episode.stop_reason, "noise_seed": self.noise_seed,  # type: ignore[union-attr]
                "maze": self.experiment.mazes[self._maze].name, "maze_seed": self.maze_seed}  # type: ignore[union-attr]
