"""dogbot's mazes as a Gymnasium environment, ``dogbot/Maze-v0`` (``pip install 'dogbot[gym]'``).

    import gymnasium, dogbot.envs
    env = gymnasium.make("dogbot/Maze-v0", maze="maze1")

(or ``gymnasium.make("dogbot.envs:dogbot/Maze-v0")``, which imports this module
itself). The environment and its observations, actions, rewards and episode
ends are described in ``dogbot.envs.maze_env.MazeEnv``.
"""

from __future__ import annotations

try:
    import gymnasium
except ModuleNotFoundError as error:  # the one line a user needs, not the bare import error
    raise ModuleNotFoundError(f"dogbot.envs needs Gymnasium ({error.name} is not installed): "
                              "pip install 'dogbot[gym]'", name=error.name) from None

from dogbot.envs.maze_env import MazeEnv, experiment_for
from dogbot.envs.mazes_in_turn import MazesInTurn

ENV_ID = "dogbot/Maze-v0"

if ENV_ID not in gymnasium.registry:
    # No TimeLimit wrapper: the episode's own rules truncate at episode.max_steps.
    gymnasium.register(id=ENV_ID, entry_point="dogbot.envs.maze_env:MazeEnv")

__all__ = ["ENV_ID", "MazeEnv", "MazesInTurn", "experiment_for"]
