"""Top-down RGB frames of an episode as it goes (the Gymnasium environment's ``render``).

The maze is drawn once; each frame removes the last frame's robot and path and
draws the new ones, as the replay animation does, so a frame costs one canvas
render rather than a whole figure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from dogbot.maze.model import Maze
from dogbot.robot import Pose
from dogbot.viz.draw import draw_maze, draw_robot, draw_trajectory, new_figure


class FrameRenderer:
    def __init__(self, maze: Maze, size: tuple[float, float] = (4.0, 4.0)):
        self.figure, self.ax = new_figure(size)
        draw_maze(self.ax, maze)
        self.figure.tight_layout()  # the axis labels inside the frame
        self.maze = maze
        self._static = set(self.ax.get_children())

    def frame(self, poses: Sequence[Pose], sensors: Sequence[Sequence[bool]], title: str = "") -> np.ndarray:
        """The maze with the path so far (one pose per step, the start first) and the robot
        at the last pose, its touching sensors in red: an (height, width, 3) uint8 array."""
        for artist in set(self.ax.get_children()) - self._static:
            artist.remove()
        draw_trajectory(self.ax, poses, sensors)
        draw_robot(self.ax, poses[-1], sensors[-1])
        self.ax.set_title(title or self.maze.name)
        canvas = self.figure.canvas
        canvas.draw()
        return np.array(canvas.buffer_rgba())[:, :, :3]  # type: ignore[attr-defined]
