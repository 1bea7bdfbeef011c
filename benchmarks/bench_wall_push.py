"""The simulator against the MuJoCo twin at a wall: how each body turns when it meets one.

The robot stands against one long wall and runs one behaviour for a few cycles
on each noise seed, in the simulator and on the twin (the config's gait and
trim): its nose at the wall, met at an angle off the wall's normal, walking
FORW; a wall along its right side, walking FORW; and a wall along its left
side, turning LEFT and RIGHT in place. For each it prints the mean turn a
cycle (rad, positive to the left) and the travel across (cm, over the
cycles), the two bodies side by side (docs/twin.md, "Robots that differ",
has the table and what it means for the programs).

    python benchmarks/bench_wall_push.py [--seeds N] [--config FILE] [--quick]

The last line is the key figure: the largest difference between the two
bodies' mean turns a cycle, and where.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from sizes import parse_sizes

from dogbot import robot
from dogbot.config import load_config
from dogbot.maze.model import Goal, Maze, Wall
from dogbot.robot import Pose
from dogbot.sim.simulator import MazeSim
from dogbot.twin.maze_body import MazeTwin

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "maze1.yaml"
WALL = 300.0
GAP = 1.0  # cm between the footprint and the wall's face at the start


def options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, default=CONFIG, help="the gait and the twin's trim (default configs/maze1.yaml)")


def facing(theta: float) -> tuple[Pose, list[Wall]]:
    """Heading 90 deg - theta under the wall y = WALL, the footprint's highest front corner GAP below its face."""
    heading = math.pi / 2 - theta
    top = max(robot.HALF_L * math.sin(heading) + side * robot.HALF_W * math.cos(heading) for side in (1, -1))
    return Pose(WALL, WALL - 1 - GAP - top, heading), [(0.0, WALL, 2 * WALL, WALL)]


def beside(side: int) -> tuple[Pose, list[Wall]]:
    """Heading up, the wall x = WALL on the robot's right (side -1) or left (side 1), GAP from the footprint."""
    return Pose(WALL + side * (1 + robot.HALF_W + GAP), 200.0, math.pi / 2), [(WALL, 0.0, WALL, 2 * WALL)]


def push(body, action: str, cycles: int, seed: int) -> tuple[float, float]:
    """One robot's mean turn a cycle and its travel across (x), over ``cycles`` cycles of ``action``."""
    first = body.reset(seed)
    last = first
    for _ in range(cycles):
        last = body.step(action)
    return (last.heading - first.heading) / cycles, last.x - first.x


def main() -> None:
    args = parse_sizes(__doc__, {"seeds": (10, 2, "noise seeds (robots) per case and body")}, options)
    config = load_config(args.config)
    cases = [(f"nose {deg} deg off the normal, FORW", facing(math.radians(deg)), "FORW", 4) for deg in (0, 10, 20, 30, 45, 60)]
    cases += [("a wall along its right side, FORW", beside(-1), "FORW", 6),
              ("a wall along its left side, LEFT", beside(1), "LEFT", 3),
              ("a wall along its left side, RIGHT", beside(1), "RIGHT", 3)]
    print(f"{'case':<40} {'simulator: turn, across':>26} {'twin: turn, across':>26}   ({args.seeds} robots each)")
    worst = (0.0, "")
    for name, (start, walls), action, cycles in cases:
        maze = Maze("push", "", 2 * WALL, 2 * WALL, tuple(walls), start, Goal(2 * WALL - 10, 10.0, 5.0))
        figures = []
        for body in (MazeSim(maze, config.robot.gait_model()), MazeTwin(maze, config.twin)):
            runs = np.array([push(body, action, cycles, seed) for seed in range(args.seeds)])
            figures.append(runs.mean(axis=0))
        (sim_turn, sim_x), (twin_turn, twin_x) = figures
        print(f"{name:<40} {sim_turn:+13.3f} rad {sim_x:+6.1f} cm {twin_turn:+13.3f} rad {twin_x:+6.1f} cm")
        worst = max(worst, (abs(sim_turn - twin_turn), name))
    print(f"largest turn difference, simulator against twin: {worst[0]:.3f} rad a cycle ({worst[1]})")


if __name__ == "__main__":
    main()
