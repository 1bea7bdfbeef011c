"""``MazesInTurn``: a multi-maze environment whose resets take its mazes in turn.

``MazeEnv`` built from a config of several maze files starts every episode in
maze 0 unless ``reset(options={"maze": i})`` says otherwise. A learner that
resets without options (a vectorised environment's automatic reset) would
then train in the first maze only while it is scored in all of them. This
wrapper gives each reset without a maze of its own the next maze, starting
at ``first``; a maze given in ``options`` is used as it is and does not
advance the turn.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np


class MazesInTurn(gym.Wrapper):  # type: ignore[type-arg]
    def __init__(self, env: gym.Env, mazes: int, first: int = 0) -> None:  # type: ignore[type-arg]
        super().__init__(env)
        if mazes < 1:
            raise ValueError(f"mazes must be at least 1, got {mazes}")
        self.mazes = mazes
        self.turn = first % mazes

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        options = dict(options or {})
        if "maze" not in options:
            options["maze"] = self.turn
            self.turn = (self.turn + 1) % self.mazes
        return self.env.reset(seed=seed, options=options)  # type: ignore[no-any-return]
