"""Generated mazes: validity over many seeds, and the share of layouts a family's solvable filter rejects.

    python benchmarks/bench_mazes.py [--config FILE] [--seeds N] [--valid N] [--quick]

First ``--valid`` seeds per size (3x3 to 5x5) are generated, written and
loaded: every file must pass the loader's checks and load as the maze the
generator made. Then the family of ``--config`` (configs/generalist.yaml by
default) probes ``--seeds`` layouts of its test range with its ``solvable``
filter, under the config's own robot and episode settings: the share it
rejects is the key figure, and it changes with the gait, so run this again
when the gait changes (the MuJoCo twin's LEFT, RIGHT and BACK). Each rejected
layout is listed with its reference programs' probe rates.
``--quick`` (CI): 10 seeds of each.
Prints, last, the rejected share with its 95 % interval.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from dogbot.binomial import wilson_interval
from dogbot.config import load_config
from dogbot.evolve.family import rejection
from dogbot.maze.generate import MazeParameters, generate
from dogbot.maze.loader import load_maze

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "configs" / "generalist.yaml"
SIZES = [(3, 3), (4, 4), (5, 5), (3, 5)]


def validity(seeds: int) -> None:
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for cols, rows in SIZES:
            for seed in range(seeds):
                made = generate(MazeParameters(seed, cols, rows))
                path = Path(tmp) / "m.yaml"
                path.write_text(made.yaml())
                if load_maze(path) != made.maze():  # load_maze raises on any failed check
                    raise SystemExit(f"seed {seed}, {cols}x{rows}: the file loads as another maze")
    count = seeds * len(SIZES)
    print(f"generator: {count} mazes ({', '.join(f'{c}x{r}' for c, r in SIZES)}, seeds 0-{seeds - 1}) all pass the "
          f"loader's checks ({(time.perf_counter() - started) / count * 1000:.0f} ms each)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=CONFIG)
    parser.add_argument("--seeds", type=int, default=200, help="layouts probed by the solvable filter")
    parser.add_argument("--valid", type=int, default=100, help="seeds per size checked for validity")
    parser.add_argument("--quick", action="store_true", help="10 of each, for CI")
    args = parser.parse_args()
    seeds, valid = (10, 10) if args.quick else (args.seeds, args.valid)
    validity(valid)
    config = load_config(args.config)
    family = config.family
    if family is None or family.solvable is None:
        raise SystemExit(f"{args.config}: not a maze family with a solvable filter")
    started = time.perf_counter()
    first = family.test[0]
    measured = rejection(config, range(first, first + seeds))
    for verdict in measured.verdicts:
        if not verdict.kept:
            rates = ", ".join(f"{name} {rate:.0%}" for name, rate in verdict.rates.items())
            print(f"rejected: seed {verdict.seed} ({family.maze(verdict.seed).name}): {rates}")
    episodes = sum(v.episodes for v in measured.verdicts)
    low, high = wilson_interval(measured.rejected, seeds)
    spec = family.solvable
    print(f"{args.config.name}: filter {', '.join(spec.programs)} in {spec.min_rate:.0%} of {spec.trials} probes, "
          f"step limit {config.episode.steps_per_metre} per metre up to {config.episode.max_steps}; "
          f"{episodes} probe episodes, {time.perf_counter() - started:.1f} s")
    print(f"rejected {measured.rejected}/{seeds} layouts ({measured.share:.1%}, 95 % CI {low:.1%}-{high:.1%})")


if __name__ == "__main__":
    main()
