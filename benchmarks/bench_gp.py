"""GP engine speed: truth-table builds, controller calls, breeding a generation.

Run: ``python benchmarks/bench_gp.py [--quick]``. Prints one figure per line.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable

from sizes import parse_sizes

from dogbot.gp import (
    behaviour_key,
    breed,
    controller_for,
    make_pset,
    random_population,
    truth_table,
)
from dogbot.vocabulary import sensors_from_index

PAPER = {"reproduction": 0.1, "crossover": 0.6, "mutation": 0.2, "permutation": 0.1}


def rate(work: Callable[[], int]) -> float:
    """Items per second of ``work`` (which returns how many items it did)."""
    start = time.perf_counter()
    done = work()
    return done / (time.perf_counter() - start)


def main() -> None:
    args = parse_sizes(__doc__, {"offspring": (500, 50, "programs bred per generation (from 100 parents)"),
                                 "repeats": (1000, 50, "times the one controller reads the 100 readings")})
    rng = random.Random(0)
    readings = [sensors_from_index(rng.randrange(64)) for _ in range(100)]
    for typing in ("strict", "loose"):
        pset = make_pset(typing)
        kept = random_population(pset, 100, 2, 4, rng)
        generation = breed(kept, args.offspring, 10, PAPER, pset, 8, (1, 3), rng)

        def episodes() -> int:
            for tree in generation:
                controller = controller_for(behaviour_key(tree, typing))
                controller.reset()
                for sensors in readings:
                    controller(sensors)
            return len(generation) * len(readings)

        def breeding() -> int:
            return len(breed(kept, args.offspring, 10, PAPER, pset, 8, (1, 3), rng))

        def calls() -> int:
            controller = controller_for(behaviour_key(generation[0], typing))
            for _ in range(args.repeats):
                for sensors in readings:
                    controller(sensors)
            return args.repeats * len(readings)

        size = sum(map(len, generation)) / len(generation)
        print(f"{typing}: mean offspring size {size:.1f} nodes")
        print(f"{typing}: breeding: {rate(breeding):,.0f} offspring per second")
        print(f"{typing}: controller calls per second, build + 100 calls each: {rate(episodes):,.0f}")
        print(f"{typing}: controller calls per second, one controller: {rate(calls):,.0f}")
        if typing == "strict":
            print(f"strict: truth tables per second: {rate(lambda: len([truth_table(t) for t in generation])):,.0f}")


if __name__ == "__main__":
    main()
