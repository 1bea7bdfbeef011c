"""``dogbot twin show``: a behaviour in the twin, from above and as leg angles over one cycle."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dogbot.legtables import LEGS
from dogbot.robot import Pose
from dogbot.twin.model import JOINTS
from dogbot.twin.trace import Trace
from dogbot.viz.draw import draw_robot, save_png
from matplotlib.figure import Figure

LEG_COLOURS = {"LF": "#1f5fbf", "RF": "#e07b00", "LH": "#2e9e44", "RH": "#b8336a"}


def draw_twin(trace: Trace, behaviour: str, out: str | Path) -> Path:
    figure = Figure(figsize=(12.0, 5.5))
    grid = figure.add_gridspec(3, 2, width_ratios=(1.1, 1.0))
    top = figure.add_subplot(grid[:, 0])
    poses = np.array(trace.poses)
    for index in [*trace.cycle_starts, len(poses) - 1]:
        x, y, heading = poses[min(index, len(poses) - 1)]
        draw_robot(top, Pose(x, y, heading), alpha=0.25)
    top.plot(poses[:, 0], poses[:, 1], color="#333333", linewidth=1.2, label="trunk")
    feet = np.array(trace.feet)
    touching = np.array(trace.touching)
    for leg_index, leg in enumerate(LEGS):
        down = touching[:, leg_index]
        top.scatter(feet[down, leg_index, 0], feet[down, leg_index, 1], s=6, color=LEG_COLOURS[leg], label=f"{leg} on the floor")
    top.set_aspect("equal")
    top.set_xlabel("x (cm)")
    top.set_ylabel("y (cm)")
    top.set_title(f"{behaviour}: {len(trace.cycle_starts) - 1} cycles from above")
    top.legend(loc="best", fontsize=7)
    _angles(figure, grid, trace)
    return save_png(figure, out)


def _angles(figure: Figure, grid, trace: Trace) -> None:  # type: ignore[no-untyped-def]
    """Commanded (dashed) and actual (solid) joint angles over the last whole cycle."""
    starts = trace.cycle_starts
    begin, end = (starts[-2], starts[-1]) if len(starts) >= 2 else (0, len(trace.times))
    times = np.array(trace.times[begin:end]) - trace.times[begin]
    commanded = np.degrees(np.array(trace.commanded[begin:end]))
    actual = np.degrees(np.array(trace.actual[begin:end]))
    for joint_index, joint in enumerate(JOINTS):
        ax = figure.add_subplot(grid[joint_index, 1])
        for leg_index, leg in enumerate(LEGS):
            colour = LEG_COLOURS[leg]
            ax.plot(times, commanded[:, leg_index, joint_index], linestyle="--", color=colour, linewidth=0.9)
            ax.plot(times, actual[:, leg_index, joint_index], color=colour, linewidth=1.2, label=leg)
        ax.set_ylabel(f"{joint} (deg)")
        if joint_index == 0:
            ax.set_title("last cycle: commanded (dashed), actual (solid), 0 = stand")
            ax.legend(loc="upper right", fontsize=7, ncol=4)
        if joint_index == len(JOINTS) - 1:
            ax.set_xlabel("time in the cycle (s)")
