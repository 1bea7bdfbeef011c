"""PPO (Stable-Baselines3, on the CPU) on the Gymnasium environment; its greedy policy is a table.

An MLP policy over the six touch bits, trained on the default reward (the
paper's fitness at the episode's end, scaled by REWARD_SCALE so that returns
are near 1), with gamma close to 1 because the reward comes only at the end. A
rollout is N_STEPS steps, N_STEPS / N_ENVS in each of N_ENVS copies of the
environment stepped in turn (SB3's DummyVecEnv, env i seeded with seed + i):
the policy then runs on a batch of readings, not one at a time, which halves a
run's time, and the runs stay deterministic. A round is the rollouts (each
followed by SB3's update) until at least N_ENVS training episodes have ended
for each maze a scoring runs in; at its end the policy's most likely action
for each of the 64 readings is the table scored as a generation's program. Why
that length: on a single maze a rollout of 128 steps a copy ends at least one
episode (of at most 100 steps) in each copy, so a round is one rollout, and 8
or more of its 11 or more episodes train. The same share holds where a scoring
costs more: a generalist episode is up to 800 steps and a scoring runs in 2
mazes, so one rollout ends about 1.4 episodes against the scoring's 6, and
rounds of one rollout spent about 80 % of the budget scoring; a round there
holds 16 training episodes. Seeded through SB3 (Python, numpy, torch and the
environment) with one torch thread, so a seed gives the same run. SB3 saves
models with cloudpickle, which dogbot never loads from a file, so a stopped
PPO run cannot resume: it says so, and is started again.

Each copy has a simulator of its own (``MazeEnv`` detaches the experiment it
is given), and the round's scoring runs on the learner's. The budget is
checked after each step of all copies against the episodes that finished, so
a run may end up to N_ENVS - 1 episodes past it; episodes still under way at
the stop are not counted.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from dogbot.baseline.run import EndRound, score, scoring_episodes, training_env
from dogbot.baseline.state import BaselineState
from dogbot.config import ExperimentConfig
from dogbot.evolve.family import GenerationDraws
from dogbot.experiment import Experiment
from dogbot.gp.table import READINGS, Table
from dogbot.interrupt import check_interrupt
from dogbot.vocabulary import ACTIONS, SENSORS, sensors_from_index

N_ENVS = 8  # divides N_STEPS
N_STEPS = 1024
BATCH_SIZE = 64
GAMMA = 0.999
ENT_COEF = 0.01
REWARD_SCALE = 1e-5

ALL_READINGS = np.array([sensors_from_index(i) for i in range(READINGS)], dtype=np.int8)
assert ALL_READINGS.shape == (READINGS, len(SENSORS))


def round_episodes(config: ExperimentConfig) -> int:
    """The training episodes a round holds at least: N_ENVS for each maze a scoring runs in."""
    return N_ENVS * config.mazes_per_evaluation


class PPOLearner:
    def __init__(self, experiment: Experiment, saved: dict[str, Any] | None):
        self.experiment = experiment
        self.rounds = GenerationDraws(experiment)  # where each round is scored

    def run(self, state: BaselineState, end_round: EndRound) -> None:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.callbacks import BaseCallback
        from stable_baselines3.common.env_util import make_vec_env

        torch.set_num_threads(1)  # one core, and the same sums every time
        made = itertools.count()  # env i starts in maze i (mod the mazes), then takes them in turn
        env = make_vec_env(lambda: training_env(self.experiment, REWARD_SCALE, first_maze=next(made)), n_envs=N_ENVS)
        model = PPO("MlpPolicy", env, n_steps=N_STEPS // N_ENVS, batch_size=BATCH_SIZE, gamma=GAMMA, ent_coef=ENT_COEF,
                    seed=self.experiment.config.seed, device="cpu", verbose=0)
        trials = scoring_episodes(self.experiment.config)  # the episodes one scoring runs
        round_training = round_episodes(self.experiment.config)
        learner = self

        class Rounds(BaseCallback):  # type: ignore[misc]
            """Counts finished episodes; ends a round at each rollout's end and the run at the budget."""

            def __init__(self) -> None:
                super().__init__()
                self.episodes = 0  # in this round
                self.stop = False

            def _on_step(self) -> bool:
                check_interrupt()
                self.episodes += int(np.sum(self.locals["dones"]))
                return not self.stop and state.episodes + self.episodes + trials < state.budget

            def _on_rollout_end(self) -> None:
                if self.episodes < round_training:
                    return  # the round goes on through the next rollout (SB3 updates the policy in between)
                episodes, self.episodes = self.episodes, 0
                self.stop = end_round(episodes + trials, [score(learner.rounds, learner.greedy(model), state.round)])

        callback = Rounds()
        model.learn(total_timesteps=state.budget * self.experiment.config.episode.max_steps + N_STEPS, callback=callback)
        if not state.finished and callback.episodes:  # the budget ran out inside a rollout: score what was learned
            episodes, callback.episodes = callback.episodes, 0
            end_round(episodes + trials, [score(self.rounds, self.greedy(model), state.round)])

    @staticmethod
    def greedy(model: Any) -> Table:
        actions, _ = model.predict(ALL_READINGS, deterministic=True)
        return tuple(ACTIONS[int(a)] for a in actions)

    def to_json(self) -> None:
        return None
