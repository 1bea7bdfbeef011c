"""Episodes per second per core: the simulator against its reference physics.

The workload is evolution's: random strict programs (depth 2-4) on maze 1 with
the config's episode limits, one process. Each round runs the same episodes
(same programs, same seeds) once on the simulator as shipped and once with
``reference=True``, the previous model's path that steps the contact solver
in every gait cycle (the baseline). Time is this process's CPU time, i.e.
episodes per second of one core; the two sides alternate and each keeps its
best round, so load from other processes (which still slows a shared core's
caches) does not fall on one side only. Prints last the ratio shipped / reference.

    python benchmarks/bench_throughput.py [--programs N] [--trials T] [--rounds R] [--quick]
"""

from __future__ import annotations

import random
import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.config import load_config
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "maze1.yaml"


def episodes_seconds(experiment: Experiment, body, keys: list, seeds: list[int]) -> float:  # type: ignore[no-untyped-def]
    start = time.process_time()
    for key in keys:
        controller = controller_for(key)
        for seed in seeds:
            experiment.run(controller, seed, body=body, referee=body, record=False)
    return time.process_time() - start


def main() -> None:
    args = parse_sizes(__doc__, {"programs": (150, 15, "random strict programs"), "trials": (2, 1, "seeds per program"),
                                 "rounds": (5, 1, "alternating rounds")})
    experiment = Experiment.from_config(load_config(CONFIG))
    trees = random_population(make_pset("strict"), args.programs, 2, 4, random.Random(0))
    keys = list(dict.fromkeys(behaviour_key(t, "strict") for t in trees))
    seeds = [episode_seed(0, 0, trial) for trial in range(args.trials)]
    shipped = experiment.make_body()
    reference = experiment.make_body(reference=True)
    best = {"shipped": float("inf"), "reference": float("inf")}
    for _ in range(args.rounds):
        for name, body in (("shipped", shipped), ("reference", reference)):
            best[name] = min(best[name], episodes_seconds(experiment, body, keys, seeds))
    episodes = len(keys) * len(seeds)
    rate = {name: episodes / seconds for name, seconds in best.items()}
    print(f"{episodes} episodes per round ({len(keys)} random strict programs x {len(seeds)} seeds, maze 1), "
          f"best of {args.rounds} alternating rounds, 1 process")
    print(f"reference (model 2 physics, every cycle through the solver): {rate['reference']:.0f} episodes per CPU second")
    print(f"shipped (closed-form free-space cycles): {rate['shipped']:.0f} episodes per CPU second")
    print(f"ratio shipped/reference: {rate['shipped'] / rate['reference']:.2f}")


if __name__ == "__main__":
    main()
