"""Tabular Q-learning over the 64 sensor readings, on the Gymnasium environment.

The state is the reading, so the greedy policy is a 64-entry table, a strict
program. The reward is the environment's default, the paper's fitness paid at
the end of the episode, on the config's noise. One-step Q-learning with
gamma = 1 (an episode is at most ``episode.max_steps`` steps), a constant
step size ALPHA and epsilon-greedy exploration, epsilon falling linearly from
1 to EPSILON_END over the first EXPLORE share of the budget. Q starts at 0,
above every fitness the robot gets without reaching the goal, so unexplored
actions look good. Training episodes take their noise seeds from the config's
seed (``episode_seed(seed, round, k, stream 4)``), and with several maze
files they take the mazes in turn; each round of ROUND episodes ends with the
greedy table scored as a generation's program.
Resuming restores Q and the generator exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dogbot.baseline.run import LEARNING_STREAM, EndRound, score, scoring_episodes, training_env, training_mazes
from dogbot.baseline.state import BaselineState
from dogbot.evolve.family import GenerationDraws
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.table import READINGS, Table
from dogbot.interrupt import check_interrupt
from dogbot.vocabulary import ACTIONS, sensor_index

ALPHA = 0.1
EPSILON_END = 0.05
EXPLORE = 0.5
ROUND = 100  # training episodes between two scorings of the greedy table
STREAM = 102  # SeedSequence key of the exploration generator
REWARD_SCALE = 1e-3  # fitness in units of its distance weight (cm); the greedy policy does not depend on it


def reading_of(observation: np.ndarray) -> int:
    """The 6-bit reading (bit i = SENSORS[i]) of an observation."""
    return sensor_index(observation.tolist())


class QLearning:
    def __init__(self, experiment: Experiment, saved: dict[str, Any] | None):
        self.experiment = experiment
        self.rounds = GenerationDraws(experiment)  # where each round is scored
        self.env = training_env(experiment, REWARD_SCALE)
        self.mazes = training_mazes(experiment)
        self.q = np.zeros((READINGS, len(ACTIONS)))
        self.rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([experiment.config.seed, STREAM])))
        if saved is not None:
            self.q = np.array(saved["q"], dtype=float)
            self.rng.bit_generator.state = saved["rng"]

    def greedy(self) -> Table:
        return tuple(ACTIONS[int(a)] for a in np.argmax(self.q, axis=1))

    def epsilon(self, episode: int, budget: int) -> float:
        return max(EPSILON_END, 1.0 - (1.0 - EPSILON_END) * episode / max(1.0, EXPLORE * budget))

    def run(self, state: BaselineState, end_round: EndRound) -> None:
        trials = scoring_episodes(self.experiment.config)  # the episodes one scoring runs
        seed = self.experiment.config.seed
        while True:
            episodes = min(ROUND, state.budget - state.episodes - trials)
            if episodes < 1:
                return
            for k in range(episodes):
                check_interrupt()
                # The maze by the episode's number, not the environment's turn, so a resumed run
                # trains in the mazes an uninterrupted one does.
                self.episode(episode_seed(seed, state.round, k, LEARNING_STREAM), self.epsilon(state.episodes + k, state.budget),
                             (state.episodes + k) % self.mazes)
            if end_round(episodes + trials, [score(self.rounds, self.greedy(), state.round)]):
                return

    def episode(self, noise_seed: int, epsilon: float, maze: int = 0) -> None:
        q, rng = self.q, self.rng
        observation, _ = self.env.reset(seed=noise_seed, options={"maze": maze})
        s = reading_of(observation)
        done = False
        while not done:
            a = int(rng.integers(len(ACTIONS))) if rng.random() < epsilon else int(np.argmax(q[s]))
            observation, reward, terminated, truncated, _ = self.env.step(a)
            s2 = reading_of(observation)
            done = terminated or truncated
            target = reward if done else reward + q[s2].max()
            q[s, a] += ALPHA * (target - q[s, a])
            s = s2

    def to_json(self) -> dict[str, Any]:
        return {"q": self.q.tolist(), "rng": self.rng.bit_generator.state}
