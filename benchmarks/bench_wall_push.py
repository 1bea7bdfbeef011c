"""The simulator against the MuJoCo twin at a wall: how each body turns when it meets one.

The robot stands against one long wall and runs one behaviour for a few cycles
on each noise seed, in the simulator and on the twin (the config's gait and
trim): its nose at the wall, met at an angle off the wall's normal, walking
FORW; a wall along its right side, walking FORW; and a wall along its left
side, turning LEFT and RIGHT in place. For each it prints the mean turn a
cycle (rad, positive to the left) and the travel across (cm, over the
cycles), the two bodies side by side (docs/twin.md, "Robots that differ",
has the table and what it means for the programs).

    python benchmarks/bench_wall_push.py [--seeds N] [--config FILE] [--fit] [--quick]

The last line is the key figure: the largest difference between the two
bodies' mean turns a cycle, and where. ``--fit`` also scans the simulator's
torque limits (``robot.gait.*.max_torque``: FORW and BACK together, LEFT and
RIGHT together) against the same twin figures, prints each pair's root-mean-square
turn difference and ends with the best pair (the smaller torque of a tie): how the shipped TURN_TORQUE was
chosen (docs/twin.md, "At a wall").
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from sizes import parse_sizes

from dogbot import robot
from dogbot.config import ExperimentConfig, load_config, with_overrides
from dogbot.maze.model import Goal, Maze, Wall
from dogbot.robot import Pose
from dogbot.sim.simulator import MazeSim
from dogbot.twin.maze_body import MazeTwin

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "maze1.yaml"
WALL = 300.0
GAP = 1.0  # cm between the footprint and the wall's face at the start


def options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, default=CONFIG, help="the gait and the twin's trim (default configs/maze1.yaml)")
    parser.add_argument("--fit", action="store_true", help="scan the simulator's torque limits against the twin")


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


WALK_TORQUES = (5e3, 1e4, 2e4, 5e4)
TURN_TORQUES = (2e4, 5e4, 1e5)


def cases() -> list[tuple[str, Maze, str, int]]:
    rows = [(f"nose {deg} deg off the normal, FORW", facing(math.radians(deg)), "FORW", 4) for deg in (0, 10, 20, 30, 45, 60)]
    rows += [("a wall along its right side, FORW", beside(-1), "FORW", 6),
             ("a wall along its left side, LEFT", beside(1), "LEFT", 3),
             ("a wall along its left side, RIGHT", beside(1), "RIGHT", 3)]
    return [(name, Maze("push", "", 2 * WALL, 2 * WALL, tuple(walls), start, Goal(2 * WALL - 10, 10.0, 5.0)), action, cycles)
            for name, (start, walls), action, cycles in rows]


def figures(make, seeds: int) -> list[np.ndarray]:  # type: ignore[no-untyped-def]
    """Per case: the mean turn a cycle and travel across over ``seeds`` robots of the body ``make(maze)`` builds."""
    out = []
    for _, maze, action, cycles in cases():
        body = make(maze)
        out.append(np.array([push(body, action, cycles, seed) for seed in range(seeds)]).mean(axis=0))
    return out


def simulator(config: ExperimentConfig, walk: float | None = None, turn: float | None = None):  # type: ignore[no-untyped-def]
    """The simulator's body maker, with the torque limits set where given."""
    overrides = {f"robot.gait.{name}.max_torque": value for names, value in ((("FORW", "BACK"), walk), (("LEFT", "RIGHT"), turn))
                 if value is not None for name in names}
    gait = with_overrides(config, overrides, "--fit").robot.gait_model()
    return lambda maze: MazeSim(maze, gait)


def main() -> None:
    args = parse_sizes(__doc__, {"seeds": (10, 2, "noise seeds (robots) per case and body")}, options)
    config = load_config(args.config)
    twin = figures(lambda maze: MazeTwin(maze, config.twin), args.seeds)
    sim = figures(simulator(config), args.seeds)
    print(f"{'case':<40} {'simulator: turn, across':>26} {'twin: turn, across':>26}   ({args.seeds} robots each)")
    worst = (0.0, "")
    for (name, *_), (sim_turn, sim_x), (twin_turn, twin_x) in zip(cases(), sim, twin):
        print(f"{name:<40} {sim_turn:+13.3f} rad {sim_x:+6.1f} cm {twin_turn:+13.3f} rad {twin_x:+6.1f} cm")
        worst = max(worst, (abs(sim_turn - twin_turn), name))
    if args.fit:
        def rms(rows: list[np.ndarray]) -> float:
            return float(np.sqrt(np.mean([(s[0] - t[0]) ** 2 for s, t in zip(rows, twin)])))

        print(f"rms turn difference (rad a cycle) by torque limit; config's: {rms(sim):.3f}")
        scores = {}
        for walk in WALK_TORQUES:
            for turn in TURN_TORQUES:
                scores[walk, turn] = rms(figures(simulator(config, walk, turn), args.seeds))
                print(f"  FORW/BACK {walk:8.0f}  LEFT/RIGHT {turn:8.0f}  {scores[walk, turn]:.3f}")
        walk, turn = min(scores, key=scores.get)
        print(f"best torque limits: FORW/BACK {walk:.0f}, LEFT/RIGHT {turn:.0f} (rms turn difference {scores[walk, turn]:.3f} rad a cycle)")
        return
    print(f"largest turn difference, simulator against twin: {worst[0]:.3f} rad a cycle ({worst[1]})")


if __name__ == "__main__":
    main()
