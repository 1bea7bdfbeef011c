"""The paper's fitness (section 4, stage 3), every weight configurable.

    Fitness = base + goal*isGoal - distance*minDistance
              - obstacle*(-1)^hasObstacle - killed*iskilled - time*Time

With the paper's weights (20000, 200000, 1000, 50000, 100000, 1000). As
printed, the obstacle term *adds* 50000 when a wall stands between the robot
and the goal at the end (``-(-1)^1 * 50000``) and subtracts it otherwise. We
keep the paper's sign as the default; set ``obstacle`` negative to flip it.
Distances are in cm.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from dogbot.episode.runner import EpisodeResult

FitnessFunction = Callable[[EpisodeResult], float]
"""A custom fitness (``dogbot.evolve.run.prepare(..., fitness=)``): one episode's
result to a number, higher is better; the paper's is ``paper_fitness``."""


@dataclass(frozen=True)
class FitnessWeights:
    base: float = 20000.0
    goal: float = 200000.0
    distance: float = 1000.0
    obstacle: float = 50000.0
    killed: float = 100000.0
    time: float = 1000.0


def paper_fitness(result: EpisodeResult, weights: FitnessWeights = FitnessWeights()) -> float:
    obstacle_sign = -1.0 if result.has_obstacle else 1.0
    return (
        weights.base
        + weights.goal * result.is_goal
        - weights.distance * result.min_distance
        - weights.obstacle * obstacle_sign
        - weights.killed * result.is_killed
        - weights.time * result.time
    )
