"""Evolution speed: the table cache's savings and the wall time of ``dogbot evolve
configs/maze1.yaml``, then whole generations on 1 worker and on all cores.

    python benchmarks/bench_evolve.py [--config FILE] [--trials N] [--generations G] [--rounds R] [--quick]

The generation rate is measured as a run spends it: ``Evolution.step`` on a
shipped config (maze 1 by default: 3 noisy trials per program and up to 10,
raced, for those that reach the goal), evaluation, racing, ranking and
breeding included; ``--trials`` overrides ``evolution.trials``. The 1-worker
and all-core runs alternate rounds and each keeps its best, so load from other
processes does not fall on one side only; both must produce the same log
(results do not depend on the worker count).
Prints, last, the 1-worker rate, the all-core rate and the speed-up.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.config import load_config
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import LocalPool, default_workers
from dogbot.experiment import Experiment

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "configs" / "maze1.yaml"


def maze1_run(options: list[str]) -> None:
    """``dogbot evolve configs/maze1.yaml`` with ``options``, timed."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "dogbot", "evolve", str(CONFIG), "--out", str(out), "--quiet", *options],
                       check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - start
        rows = (out / "log.csv").read_text().splitlines()[1:]
        evaluated = sum(int(r.split(",")[1]) for r in rows)
        cached = sum(int(r.split(",")[2]) for r in rows)
        solved = '"finished": "solved"' in (out / "checkpoint.json").read_text()
    print(f"table cache: {cached} of {evaluated + cached} evaluations saved ({cached / (evaluated + cached):.0%})")
    print(f"maze1 run: {len(rows)} generations, {'solved' if solved else 'not solved'}")
    print(f"wall time of dogbot evolve configs/maze1.yaml {' '.join(options)}".rstrip() + f": {wall:.1f} s")


def generations(evaluator: LocalPool, experiment: Experiment, count: int) -> tuple[float, int, list]:
    """Wall time of ``count`` generations from the initial population, episodes run, and the log."""
    evolution = Evolution(experiment, evaluator)
    state = evolution.initial_state()
    start = time.perf_counter()
    for _ in range(count):
        evolution.step(state)
    seconds = time.perf_counter() - start
    log = [{k: v for k, v in row.items() if k != "elapsed_s"} for row in state.log]
    return seconds, sum(row["evaluations"] for row in log), log


def main() -> None:
    def more(parser: argparse.ArgumentParser) -> None:
        parser.add_argument("--config", type=Path, default=CONFIG, help="the config whose generations are timed")
        parser.add_argument("--trials", type=int, help="evolution.trials (default: the config's)")

    args = parse_sizes(__doc__, {"generations": (3, 1, "generations per round"),
                                 "rounds": (5, 1, "alternating rounds")}, more)
    # --quick: the whole command still runs, one generation and a short validation.
    maze1_run(["--generations", "1", "--set", "evolution.validation.trials=10", "--workers", "1"] if args.quick else [])

    overrides = {"evolution.stop_on_success": False, "evolution.generations": args.generations + 1}
    if args.trials is not None:
        overrides["evolution.trials"] = args.trials
    experiment = Experiment.from_config(load_config(args.config, overrides))
    cores = default_workers()
    best = {1: float("inf"), cores: float("inf")}
    logs = {}
    with LocalPool(experiment, 1) as one, LocalPool(experiment, cores) as many:
        many.evaluate([("tokens", ("FORW",)), ("tokens", ("LEFT",))], [0])  # start both workers outside the timing
        for _ in range(args.rounds):
            for workers, evaluator in ((1, one), (cores, many)):
                seconds, episodes, logs[workers] = generations(evaluator, experiment, args.generations)
                best[workers] = min(best[workers], seconds)
    if logs[1] != logs[cores]:
        raise SystemExit("the logs of 1 worker and of all cores differ")
    rate = {w: episodes / s for w, s in best.items()}
    ev = experiment.config.evolution
    print(f"{args.config.name}, {ev.trials} trials per program (up to {ev.most_trials} for those reaching the goal), "
          f"{args.generations} generations per round ({episodes} episodes), best of {args.rounds} alternating rounds")
    print(f"episodes/s in whole generations, 1 worker: {rate[1]:.0f}")
    print(f"episodes/s in whole generations, {cores} workers: {rate[cores]:.0f}")
    print(f"speed-up {cores} workers / 1 worker: x{rate[cores] / rate[1]:.2f}")


if __name__ == "__main__":
    main()
