"""Random search over the policy space the learners search: uniformly random 64-entry tables.

Each round draws ``gp.population`` tables (fewer when the budget is nearly
spent) and scores each on the round's ``evolution.trials`` episodes in each of
the round's mazes, as a generation of evolution is scored. Random *programs* (GP's own generator) are
evolution's ``selection.method: random``; a table is what Q-learning and PPO learn.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dogbot.baseline.run import EndRound, score, scoring_episodes
from dogbot.baseline.state import BaselineState
from dogbot.evolve.family import GenerationDraws
from dogbot.experiment import Experiment
from dogbot.gp.table import READINGS
from dogbot.interrupt import check_interrupt
from dogbot.vocabulary import ACTIONS

STREAM = 101  # SeedSequence key of this method's generator


class RandomTables:
    def __init__(self, experiment: Experiment, saved: dict[str, Any] | None):
        self.experiment = experiment
        self.rounds = GenerationDraws(experiment)  # where each round is scored
        self.rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([experiment.config.seed, STREAM])))
        if saved is not None:
            self.rng.bit_generator.state = saved["rng"]

    def run(self, state: BaselineState, end_round: EndRound) -> None:
        trials = scoring_episodes(self.experiment.config)  # the episodes one scoring runs
        while True:
            tables = min(self.experiment.config.gp.population, (state.budget - state.episodes) // trials)
            if tables < 1:
                return
            scored = []
            for _ in range(tables):
                check_interrupt()
                table = tuple(ACTIONS[i] for i in self.rng.integers(len(ACTIONS), size=READINGS))
                scored.append(score(self.rounds, table, state.round))
            if end_round(tables * trials, scored):
                return

    def to_json(self) -> dict[str, Any]:
        return {"rng": self.rng.bit_generator.state}
