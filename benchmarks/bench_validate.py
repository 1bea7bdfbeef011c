"""What validation costs: the stopping rule's screening inside runs, and a full validation.

Run: ``python benchmarks/bench_validate.py [--quick]``. Evolves configs/maze2.yaml
for 10 generations on seeds 0-2 (one worker), then validates the best program of
the first run on 100 episodes with 1 and 2 workers, alternating rounds so that
other load hits both alike (--quick: one run of 1 generation, validations of
10 episodes, one round). Prints one figure per line; the key figure, the
screening's episodes as a share of evolution's, comes last.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.evolve.run import advance, prepare
from dogbot.evolve.validation import validate
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key
from dogbot.programfile import load_program

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "maze2.yaml"


def main() -> None:
    args = parse_sizes(__doc__, {"runs": (3, 1, "evolution runs, seeds 0 on"),
                                 "generations": (10, 1, "generations per run"),
                                 "trials": (100, 10, "validation episodes, in the runs and timed"),
                                 "rounds": (3, 1, "alternating timing rounds")})
    trials = {"evolution.validation.trials": args.trials}
    screened = screening = evolution = 0
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(args.runs):
            handle = prepare(CONFIG, out=Path(tmp) / f"s{seed}", seed=seed, generations=args.generations,
                             overrides=trials)
            state = advance(handle, 1)
            screened += len(state.validated)
            screening += sum(v["episodes"] for v in state.validated)
            evolution += sum(row["evaluations"] for row in state.log)
        loaded = load_program(Path(tmp) / "s0" / "best.json")
        experiment = Experiment.from_config(loaded.config)
        key = behaviour_key(loaded.tree, loaded.record["typing"])
        best = {1: float("inf"), 2: float("inf")}
        for _ in range(args.rounds):
            for workers in (1, 2):
                start = time.perf_counter()
                validate([experiment], key, args.trials, workers=workers)
                best[workers] = min(best[workers], time.perf_counter() - start)
    for workers, seconds in best.items():
        print(f"full validation, {args.trials} episodes, {workers} worker(s): {seconds:.2f} s "
              f"({args.trials / seconds:.0f} episodes/s)")
    print(f"screening: {screened} candidates in {args.runs} runs, {screening / max(screened, 1):.1f} episodes each "
          f"(a full validation: {args.trials})")
    print(f"screening cost: {screening} episodes = {100 * screening / evolution:.1f} % of the {evolution} evolution episodes")


if __name__ == "__main__":
    main()
