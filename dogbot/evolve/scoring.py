"""Scoring one program: its episodes on given noise seeds, and their mean fitness.

A strict program is a pure function of the six sensor bits, so its truth
table is its behaviour: programs with equal tables get one shared evaluation.
A loose program has state, so only identical token lists share one. An
evaluation depends only on the behaviour key and the seeds, so any process,
local or on a cluster, gives the same result.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from typing import Annotated, Any

from pydantic import Field, Strict

from dogbot.experiment import Experiment
from dogbot.gp.controller import controller_for
from dogbot.validation import Schema


class Trial(Schema):
    """One episode of a program: its noise seed, fitness, the paper's terms and the final pose."""

    seed: int = Field(ge=0)  # episode_seed's: never negative
    fitness: float
    terms: dict[str, bool | int | float]
    final: Annotated[tuple[float, float, float], Strict(False)]  # x, y, heading (a JSON list in files)
    maze: int = Field(0, ge=0)  # which maze of a multi-maze config


class Evaluation(Schema):
    """A program's trials and their mean fitness: what evolution ranks, and what a
    checkpoint stores (validated by this same model when a run resumes)."""

    fitness: float  # mean over the trials
    trials: Annotated[tuple[Trial, ...], Strict(False), Field(min_length=1)]

    @property
    def reached_goal(self) -> bool:
        """True when every trial reached the goal."""
        return all(t.terms["isGoal"] for t in self.trials)

    def to_json(self) -> dict[str, Any]:
        return self.model_dump(mode="json")


def evaluate_key(experiment: Experiment, key: Hashable, seeds: Sequence[int]) -> Evaluation:
    """Every seed in every maze of the experiment (one trial each, seed by seed)."""
    controller = controller_for(key)
    trials = []
    for seed in seeds:
        for maze in range(len(experiment.mazes)):
            result = experiment.run(controller, seed, record=False, maze=maze)
            final = result.final
            trials.append(Trial(seed=seed, fitness=experiment.fitness(result), terms=result.terms(),
                                final=(final.x, final.y, final.heading), maze=maze))
    return Evaluation(fitness=math.fsum(t.fitness for t in trials) / len(trials), trials=tuple(trials))
