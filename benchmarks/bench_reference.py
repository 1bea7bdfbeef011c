"""The shipped mazes against their reference programs, at full size.

For each maze, under its shipped config (configs/<maze>.yaml: maze 1 runs 150
steps): the hand-written reference program (dogbot.evolve.reference) on
100 fresh validation seeds (target: at least 95 % reach the goal), and 10000
random programs, one noisy episode each (target: at most 2 %), and the share of
them that reach the goal in at least 90 % of 30 fresh episodes, the solvers a
random initial population would already hold. From that share, the chance that
a random population of 100 holds one (the generalisation issue's target: at most
5 %, so a share of at most about 0.05 %). Also maze 2's program (left on every
contact) in each maze: the U-turns to the right of maze 1 and the U-turn maze 2 defeat it.
With --fans DIR it draws each reference program's fan (docs/reference-programs.md
shows them).

    python benchmarks/bench_reference.py [--fans docs] [--set KEY=VALUE]... [--quick]

``--set`` changes every maze's config as ``dogbot validate --set`` does, e.g. the
MuJoCo twin's gait (docs/twin-gait-transition.md).

The last line is the key figure, over the mazes: the worst reference rate, the worst
random rate, the worst random solver share and the chance a population of 100 holds
a solver.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.config import load_config, parse_settings, with_overrides
from dogbot.evolve.reference import (
    LEFT_ON_CONTACT,
    REFERENCE_PROGRAMS,
    program_key,
    random_program_rates,
)
from dogbot.evolve.validate_command import fan_panels
from dogbot.evolve.validation import validate
from dogbot.experiment import Experiment
from dogbot.viz.fan import fan_plot

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
POPULATION = 100  # the shipped configs' gp.population


def options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--fans", type=Path, help="folder for reference-<maze>.png")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="change every maze's config, e.g. robot.gait.LEFT.turn=0.56 (repeatable)")


def main() -> None:
    args = parse_sizes(__doc__, {"trials": (100, 10, "validation episodes per reference program"),
                                 "random": (10000, 50, "random programs"),
                                 "episodes": (30, 5, "fresh episodes a random program gets to reach the goal in 90 %")},
                       options)
    overrides = parse_settings(args.set)
    worst_reference, worst_random, worst_solvers = 1.0, 0.0, 0.0
    for name, tokens in sorted(REFERENCE_PROGRAMS.items()):
        config = load_config(CONFIGS / f"{name}.yaml")  # the maze's shipped config: its episode settings
        experiment = Experiment.from_config(with_overrides(config, overrides, "--set"))
        started = time.perf_counter()
        result = validate([experiment], program_key(tokens), args.trials, trajectories=args.fans is not None)
        low, high = result.interval
        rate, solvers = random_program_rates(experiment, args.random, episodes=args.episodes)
        print(f"{name}: reference {result.successes}/{result.trials} ({result.rate:.0%}, 95 % CI {low:.0%}-{high:.0%}),"
              f" median {result.median_steps} steps; random programs {rate:.2%} of {args.random} in one episode,"
              f" {solvers:.3%} in >= 90 % of {args.episodes}"
              f" ({time.perf_counter() - started:.1f} s)")
        if args.fans is not None:
            args.fans.mkdir(parents=True, exist_ok=True)
            print(f"  wrote {fan_plot(fan_panels([experiment.maze], result), args.fans / f'reference-{name}.png')}")
        worst_reference, worst_random = min(worst_reference, result.rate), max(worst_random, rate)
        worst_solvers = max(worst_solvers, solvers)
        # Where left on contact is the reference itself (maze 2), its episodes are those above.
        other = result if tokens == LEFT_ON_CONTACT else validate([experiment], program_key(LEFT_ON_CONTACT), args.trials)
        print(f"{name}: left on every contact {other.successes}/{other.trials}")
    population = 1 - (1 - worst_solvers) ** POPULATION
    print(f"worst reference rate {worst_reference:.0%} (target >= 95 %), worst random rate {worst_random:.2%} (target <= 2 %),"
          f" worst random solver share {worst_solvers:.3%}, so a random population of {POPULATION} holds a solver"
          f" with chance {population:.1%} (target <= 5 %)")


if __name__ == "__main__":
    main()
