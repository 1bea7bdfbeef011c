"""An experiment: a validated config with its maze(s), able to build bodies and score programs.

Evolution, replay and the virtual robot all score a program through
``Experiment.run`` and ``Experiment.fitness``, so they cannot disagree. With
several mazes (``maze:`` a list) ``maze`` is the first and ``run(..., maze=i)``
picks another; replay and pictures use the first. A maze family's config
stands for the mazes in its ``maze.drawn`` (dogbot.evolve.family draws them).

The step limit: ``episode.max_steps``, or with ``episode.steps_per_metre``
ceil(steps_per_metre x L / 100), at most ``max_steps``, where L is the maze's
shortest path in cm (the geodesic distance field's value at the start: the
robot's centre from its start to the goal centre, keeping clear of the walls).

``body_kind`` says what the episodes run on: the pymunk simulator (``sim``, what
evolution uses) or the MuJoCo twin (``twin``, the optional extra; its noise is
its own, so ``robot.randomize`` and the gait model do not apply to it).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

import math

import numpy as np

from dogbot.config import ExperimentConfig, RandomizeConfig, check_maze_exists
from dogbot.episode.body import Body, Controller, Referee
from dogbot.episode.fitness import FitnessFunction, paper_fitness
from dogbot.episode.runner import Episode, EpisodeLimits, EpisodeResult, run_episode
from dogbot.errors import ConfigError
from dogbot.maze.freespace import geodesic_distance_field
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Maze
from dogbot.sim.gait import GaitModel
from dogbot.sim.randomize import episode_gait, has_builds
from dogbot.sim.simulator import MazeSim
from dogbot.twin.engine import mujoco
from dogbot.twin.maze_body import MazeTwin
from dogbot.vocabulary import BODIES, SIM, TWIN


def episode_seed(run_seed: int, generation: int, trial: int, stream: int = 0) -> int:
    """The noise seed of one episode: a pure function of where it sits in the run,
    so it does not depend on the number of workers or on a resume.
    ``stream`` separates evaluation (0) from confirmation (1) seeds."""
    return int(np.random.SeedSequence([run_seed, stream, generation, trial]).generate_state(1, np.uint32)[0])


def shortest_path(maze: Maze) -> float:
    """The robot's centre's shortest way from the start to the goal centre (cm)."""
    return geodesic_distance_field(maze).distance(maze.start.x, maze.start.y)


def step_limit(maze: Maze, steps_per_metre: float, max_steps: int) -> int:
    return max(1, min(max_steps, math.ceil(steps_per_metre * shortest_path(maze) / 100)))


@dataclass
class Experiment:
    config: ExperimentConfig
    maze: Maze
    others: tuple[Maze, ...] = ()  # the further mazes of a multi-maze config
    score: FitnessFunction | None = None  # a custom fitness in place of the config's paper fitness
    body_kind: str = SIM  # one of vocabulary.BODIES
    _bodies: dict[int, MazeSim | MazeTwin] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.body_kind not in BODIES:
            raise ValueError(f"unknown body kind {self.body_kind!r} (expected one of {', '.join(BODIES)})")
        if self.body_kind == TWIN:
            mujoco()  # a missing extra is one line now, before any episode or worker starts

    @classmethod
    def from_config(cls, config: ExperimentConfig, source: str | None = None, key_prefix: str = "",
                    body_kind: str = SIM) -> "Experiment":
        """``source`` and ``key_prefix`` name where the config came from, for errors."""
        family = config.family
        if family is not None:
            if not family.drawn:
                raise ConfigError("a maze family stands for no maze until some are drawn", source=source,
                                  key=f"{key_prefix}maze.drawn")
            generated = [family.maze(seed) for seed in family.drawn]
            return cls(config, generated[0], tuple(generated[1:]), body_kind=body_kind)
        if source is not None:
            check_maze_exists(config, source, key_prefix)
        files, hashes = config.maze_files(), config.maze_hashes()
        mazes = []
        for i, (path, expected) in enumerate(zip(files, hashes)):
            maze = load_maze(path)
            if expected and expected != maze.sha256:
                raise ConfigError(
                    f"{path} has changed since this config was written (sha256 {maze.sha256[:12]}..., "
                    f"expected {expected[:12]}...)",
                    source=source,
                    key=f"{key_prefix}maze_sha256" + (f"[{i}]" if isinstance(config.maze_sha256, list) else ""),
                )
            mazes.append(maze)
        return cls(config, mazes[0], tuple(mazes[1:]), body_kind=body_kind)

    @property
    def mazes(self) -> tuple[Maze, ...]:
        return (self.maze, *self.others)

    def detached(self) -> "Experiment":
        """The same experiment with bodies of its own. A body holds one episode's robot, so two
        episodes that run at once (a vectorised environment's copies, or a scoring beside an
        unfinished training episode) must not share an experiment."""
        return replace(self)

    def per_maze(self) -> list["Experiment"]:
        """One single-maze experiment per maze (validation reports each maze)."""
        if not self.others:
            return [self]
        return [Experiment(self.config.for_maze(i), m, score=self.score, body_kind=self.body_kind)
                for i, m in enumerate(self.mazes)]

    def _distance(self, index: int):  # type: ignore[no-untyped-def]
        if self.config.fitness.distance_metric == "geodesic":
            return geodesic_distance_field(self.mazes[index]).distance
        return None

    def make_body(self, maze: int = 0, *, reference: bool = False) -> MazeSim:
        """The simulator of maze ``maze`` (whatever ``body_kind``: the virtual robot and
        the emulated brain board wrap it). ``reference``: the simulator that steps the
        contact solver in every cycle (tests, benchmarks)."""
        robot = self.config.robot
        return MazeSim(
            self.mazes[maze],
            robot.gait_model(),
            substeps=robot.substeps,
            cycle_seconds=robot.cycle_seconds,
            distance=self._distance(maze),
            reference=reference,
        )

    def make_twin(self, maze: int = 0) -> MazeTwin:
        """The MuJoCo twin in maze ``maze``: its model is built here, once."""
        return MazeTwin(self.mazes[maze], self.config.twin, distance=self._distance(maze))

    def body_for(self, maze: int = 0) -> MazeSim | MazeTwin:
        """The ``body_kind`` body of maze ``maze``, one per maze, reused across episodes
        (a reset puts the robot back at the start)."""
        if maze not in self._bodies:
            self._bodies[maze] = self.make_twin(maze) if self.body_kind == TWIN else self.make_body(maze)
        return self._bodies[maze]

    def limits(self, maze: int = 0) -> EpisodeLimits:
        """The step limit in maze ``maze`` (see the module's docstring) and the dead rule."""
        episode = self.config.episode
        if episode.steps_per_metre is None:
            return episode.limits()
        return EpisodeLimits(step_limit(self.mazes[maze], episode.steps_per_metre, episode.max_steps),
                             episode.dead_repeats)

    @property
    def body(self) -> MazeSim | MazeTwin:
        return self.body_for(0)

    def run(
        self,
        controller: Controller,
        seed: int,
        *,
        body: Body | None = None,
        referee: Referee | None = None,
        record: bool = True,
        maze: int = 0,
    ) -> EpisodeResult:
        """One episode on maze ``maze``'s body (its own referee), or on ``body``
        judged by ``referee`` if any."""
        if body is None:
            body = referee = self.body_for(maze)
        self._ready(body, seed)
        return run_episode(controller, body, self.limits(maze), referee=referee, seed=seed, record=record)

    def episode(self, seed: int, *, maze: int = 0, record: bool = True) -> Episode:
        """The episode ``run`` would run with ``seed`` on maze ``maze``'s body, begun,
        for a caller that chooses the actions itself (the Gymnasium environment).
        It ends the same way, step for step; the caller halts the body when it is over."""
        body = self.body_for(maze)
        self._ready(body, seed)
        episode = Episode(body, self.limits(maze), referee=body, record=record)
        episode.begin(seed)
        return episode

    @cached_property
    def _drawn_robots(self) -> tuple[GaitModel, RandomizeConfig] | None:
        """The gait each episode's robot is drawn from and the envelope it is drawn in; None
        when every episode walks the config's gait as it is. Worked out once, not per episode."""
        robot = self.config.robot
        gait = robot.gait_model()
        if robot.randomize is None and not has_builds(gait):
            return None
        return gait, robot.randomize or RandomizeConfig()

    def _ready(self, body: Body, seed: int) -> None:
        # The simulator itself, or the one a simulated robot drives through its link or its
        # brain board (--port sim, brain-sim): the same robot, so the same drawn gait.
        sim = body if isinstance(body, MazeSim) else getattr(body, "simulator", None)
        drawn = self._drawn_robots
        if drawn is not None and isinstance(sim, MazeSim):
            # The episode's own robot: gait means drawn from its seed (the
            # simulator's noise stream is left as it is).
            gait, envelope = drawn
            sim.gait = episode_gait(gait, envelope.step, envelope.turn, seed)

    def fitness(self, result: EpisodeResult) -> float:
        if self.score is not None:
            return float(self.score(result))
        return paper_fitness(result, self.config.fitness.weights())
