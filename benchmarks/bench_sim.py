"""Simulator speed against the physics floor.

Prints episodes per second for a fixed random controller on maze 1 (the full
episode runner: sensors, controller, gait noise, bookkeeping), then the
physics floor of model 2, which stepped the space in every gait cycle: the
same number of ``Space.step`` calls on the same scene with nothing else; and
last their ratio (episode rate / floor rate). Model 2 reached about 0.55;
model 3 takes contact-free cycles in closed form, so it can beat the floor.

    python benchmarks/bench_sim.py [--episodes N] [--rounds R] [--quick]
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from sizes import parse_sizes

from dogbot.episode.runner import EpisodeLimits, run_episode
from dogbot.maze.loader import load_maze
from dogbot.sim.simulator import MazeSim
from dogbot.vocabulary import ACTIONS

MAZE = Path(__file__).resolve().parents[1] / "mazes" / "maze1.yaml"


class RandomTable:
    """A fixed random controller: a random action per sensor reading."""

    def __init__(self, seed: int):
        rng = np.random.default_rng(seed)
        self.table = {}
        self.rng = rng

    def reset(self) -> None:
        pass

    def __call__(self, sensors):
        action = self.table.get(sensors)
        if action is None:
            action = self.table[sensors] = ACTIONS[int(self.rng.integers(4))]
        return action


def runner_seconds(sim: MazeSim, episodes: int, first_seed: int) -> tuple[float, int]:
    """Wall time of ``episodes`` full episodes, and how many Space.step calls model 2 made for them."""
    limits = EpisodeLimits(max_steps=100, dead_repeats=100)  # every episode runs its full 100 steps
    controller = RandomTable(0)
    steps = 0
    start = time.perf_counter()
    for episode in range(first_seed, first_seed + episodes):
        steps += run_episode(controller, sim, limits, referee=sim, seed=episode, record=False).time
    seconds = time.perf_counter() - start
    return seconds, steps * (sim.substeps + sim.settle_steps) + episodes  # + the settling step of each reset


def floor_seconds(sim: MazeSim, space_steps: int) -> float:
    """The same scene and number of Space.step calls, nothing else."""
    sim.reset(0)
    sim.control.velocity = (10.0, 0.0)
    space, dt = sim.space, sim.dt
    start = time.perf_counter()
    for _ in range(space_steps):
        space.step(dt)
    return time.perf_counter() - start


def main() -> None:
    args = parse_sizes(__doc__, {"episodes": (60, 5, "episodes per round"), "rounds": (5, 1, "alternating rounds")})
    sim = MazeSim(load_maze(MAZE))
    # Alternate the two measurements and keep each one's best round, so a
    # burst of load on the machine does not land on one side only.
    runner_best = floor_best = float("inf")
    for round_ in range(args.rounds):
        seconds, space_steps = runner_seconds(sim, args.episodes, round_ * args.episodes)
        runner_best = min(runner_best, seconds)
        floor_best = min(floor_best, floor_seconds(sim, space_steps))
    episode_rate = args.episodes / runner_best
    floor_rate = args.episodes / floor_best
    print(f"{args.rounds} rounds of {args.episodes} episodes of 100 steps, {space_steps / args.episodes:.0f} Space.step calls each")
    print(f"episode runner: {episode_rate:.1f} episodes/s (best round)")
    print(f"physics floor:  {floor_rate:.1f} episodes/s (Space.step alone, best round)")
    print(f"ratio runner/floor: {episode_rate / floor_rate:.2f}")


if __name__ == "__main__":
    main()
