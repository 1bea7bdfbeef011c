"""An experiment: a validated config with its maze(s), able to build bodies and score programs.

Evolution, replay and the virtual robot all score a program through
``Experiment.run`` and ``Experiment.fitness``, so they cannot disagree. With
several mazes (``maze:`` a list) ``maze`` is the first and ``run(..., maze=i)``
picks another; replay and pictures use the first.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dogbot.config import ExperimentConfig
from dogbot.episode.body import Body, Controller, Referee
from dogbot.episode.fitness import paper_fitness
from dogbot.episode.runner import Episode, EpisodeResult, run_episode
from dogbot.errors import ConfigError
from dogbot.maze.loader import load_maze
from dogbot.maze.model import Maze
from dogbot.sim.randomize import episode_gait
from dogbot.sim.simulator import MazeSim


def episode_seed(run_seed: int, generation: int, trial: int, stream: int = 0) -> int:
    """The noise seed of one episode: a pure function of where it sits in the run,
    so it does not depend on the number of workers or on a resume.
    ``stream`` separates evaluation (0) from confirmation (1) seeds."""
    return int(np.random.SeedSequence([run_seed, stream, generation, trial]).generate_state(1, np.uint32)[0])


def check_maze_exists(config: ExperimentConfig, source: str | Path, key_prefix: str = "") -> None:
    """The maze file's own errors name the maze; a missing one is the config's problem: name both."""
    files = config.maze_files()
    for i, path in enumerate(files):
        if not Path(path).is_file():
            key = f"{key_prefix}maze" + (f"[{i}]" if not isinstance(config.maze, str) else "")
            raise ConfigError(f"{path}: no such maze file", source=source, key=key)


@dataclass
class Experiment:
    config: ExperimentConfig
    maze: Maze
    others: tuple[Maze, ...] = ()  # the further mazes of a multi-maze config
    _bodies: dict[int, MazeSim] = field(default_factory=dict, init=False, repr=False, compare=False)

    @classmethod
    def from_config(cls, config: ExperimentConfig, source: str | None = None, key_prefix: str = "") -> "Experiment":
        """``source`` and ``key_prefix`` name where the config came from, for errors."""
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
        return cls(config, mazes[0], tuple(mazes[1:]))

    @property
    def mazes(self) -> tuple[Maze, ...]:
        return (self.maze, *self.others)

    def per_maze(self) -> list["Experiment"]:
        """One single-maze experiment per maze (validation reports each maze)."""
        if not self.others:
            return [self]
        return [Experiment(self.config.for_maze(i), m) for i, m in enumerate(self.mazes)]

    def _distance(self, index: int):  # type: ignore[no-untyped-def]
        if self.config.fitness.distance_metric == "geodesic":
            from dogbot.maze.freespace import geodesic_distance_field

            return geodesic_distance_field(self.mazes[index]).distance
        return None

    def make_body(self, maze: int = 0, *, reference: bool = False) -> MazeSim:
        """``reference``: the simulator that steps the contact solver in every cycle (tests, benchmarks)."""
        robot = self.config.robot
        return MazeSim(
            self.mazes[maze],
            robot.gait_model(),
            substeps=robot.substeps,
            cycle_seconds=robot.cycle_seconds,
            distance=self._distance(maze),
            reference=reference,
        )

    def body_for(self, maze: int = 0) -> MazeSim:
        """One simulator per maze, reused across episodes (reset rebuilds its space)."""
        if maze not in self._bodies:
            self._bodies[maze] = self.make_body(maze)
        return self._bodies[maze]

    @property
    def body(self) -> MazeSim:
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
        """One episode on maze ``maze``'s simulator (its own referee), or on ``body``
        judged by ``referee`` if any."""
        if body is None:
            body = referee = self.body_for(maze)
        self._ready(body, seed)
        return run_episode(controller, body, self.config.episode.limits(), referee=referee, seed=seed, record=record)

    def episode(self, seed: int, *, maze: int = 0, record: bool = True) -> Episode:
        """The episode ``run`` would run with ``seed`` on maze ``maze``'s simulator, begun,
        for a caller that chooses the actions itself (the Gymnasium environment).
        It ends the same way, step for step; the caller halts the body when it is over."""
        body = self.body_for(maze)
        self._ready(body, seed)
        episode = Episode(body, self.config.episode.limits(), referee=body, record=record)
        episode.begin(seed)
        return episode

    def _ready(self, body: Body, seed: int) -> None:
        randomize = self.config.robot.randomize
        if randomize is not None and isinstance(body, MazeSim):
            # The episode's own robot: gait means drawn from its seed (the
            # simulator's noise stream is left as it is).
            body.gait = episode_gait(self.config.robot.gait_model(), randomize.step, randomize.turn, seed)

    def fitness(self, result: EpisodeResult) -> float:
        return paper_fitness(result, self.config.fitness.weights())
