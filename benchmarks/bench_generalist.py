"""The generalist run's time: whole generations of configs/generalist.yaml, and where it goes.

    python benchmarks/bench_generalist.py [--config FILE] [--generations G] [--workers N] [--quick]

Each generation is timed in two parts as a run spends it: drawing its mazes
(the train draw with the solvable filter's probe episodes, and building the
mazes) and ``Evolution.step`` (evaluation, racing, ranking, breeding). Then
the end-of-run validation of one program (the best found) in the test mazes,
which a run pays for its best, its hall of fame and its finalists (those
without a block from screening; the generalist's 3 finalists are 1,200
episodes). ``--quick`` (CI): a cut-down
population, 2 generations, 3 test mazes of 2 trials.
Prints, last, the mean seconds per generation and the estimate for a whole run.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from dogbot.config import load_config
from dogbot.evolve.backends import make_evaluator
from dogbot.evolve.family import held_out_experiments, run_experiment
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import default_workers
from dogbot.evolve.validation import validate

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "configs" / "generalist.yaml"
QUICK = {"gp.population": 30, "gp.parents": 15, "gp.offspring": 30, "gp.elite": 3,
         "evolution.validation.mazes": 3, "evolution.validation.trials": 2}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=CONFIG)
    parser.add_argument("--generations", type=int, default=4)
    parser.add_argument("--workers", type=int, default=default_workers())
    parser.add_argument("--quick", action="store_true", help="a cut-down run, for CI")
    args = parser.parse_args()
    # Whole generations, so no stop and no screening, and then no finalists to choose.
    overrides = {"evolution.stop_on_success": False, "evolution.finalists": 0, **(QUICK if args.quick else {})}
    generations = 2 if args.quick else args.generations
    config = load_config(args.config, overrides)
    started = time.perf_counter()
    experiment = run_experiment(config)
    evolution = Evolution(experiment, make_evaluator(experiment, args.workers, backend="local"))
    state = evolution.initial_state()
    print(f"{config.name}: {config.family.describe() if config.family else config.maze}, "
          f"{config.gp.population}/{config.gp.offspring} programs, {args.workers} workers; "
          f"start {time.perf_counter() - started:.1f} s")
    totals = []
    with evolution.evaluator:
        for g in range(generations):
            begin = time.perf_counter()
            drawn = evolution.generation_experiment(g)
            draw = time.perf_counter() - begin
            row = evolution.step(state)
            total = time.perf_counter() - begin
            totals.append(total)
            steps = [drawn.limits(m).max_steps for m in range(len(drawn.mazes))]
            print(f"generation {g}: {total:.1f} s ({draw:.1f} s drawing {len(drawn.mazes)} mazes, step limits {steps}; "
                  f"{row['evaluations']} episodes, {row['cache_hits']} cached, {row['reached_goal']} candidates)")
    settings = config.evolution.validation
    begin = time.perf_counter()
    tests = held_out_experiments(config, settings.mazes)
    drawn_tests = time.perf_counter() - begin
    result = validate(tests, evolution.key_of(state.best["program"]), settings.trials, workers=args.workers)
    validating = time.perf_counter() - begin
    print(f"validation of one program in {settings.mazes} test mazes x {settings.trials} episodes: {validating:.1f} s "
          f"({drawn_tests:.1f} s drawing the test mazes; the best passes in {result.passed_mazes(settings.min_rate)})")
    per_generation = statistics.fmean(totals)
    whole = per_generation * (config.evolution.generations + 1)
    print(f"seconds per generation {per_generation:.1f}; a whole run of {config.evolution.generations + 1} "
          f"generations about {whole / 60:.1f} min plus validation")


if __name__ == "__main__":
    main()
