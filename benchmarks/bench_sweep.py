"""Sweep speed-up: the same sweep on two local worker processes against one.

    python benchmarks/bench_sweep.py [--seeds 0-3] [--generations 4] [--offspring 200] [--quick]

Each worker runs whole runs with one evaluation process, so on a machine with
two free cores the ideal is 2.0; the gap is process start-up and the last run
running alone. Also checks that both sweeps made the same runs. Prints the
ratio last.
"""

from __future__ import annotations

import csv
import tempfile
import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.study.execute import run_local
from dogbot.study.seeds import parse_seeds
from dogbot.study.sweep import plan_sweep, start_manifest

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "configs" / "maze1.yaml"


def timed_sweep(out: Path, seeds: list[int], overrides: dict, workers: int) -> float:
    plan = plan_sweep([str(CONFIG)], seeds, out, overrides)
    start_manifest(plan)
    start = time.perf_counter()
    run_local(plan, workers, again="(benchmark)", show_progress=False)
    return time.perf_counter() - start


def logs(out: Path) -> list[list[dict[str, str]]]:
    found = []
    for path in sorted(out.glob("*/seed-*/log.csv")):
        with open(path) as handle:
            found.append([{k: v for k, v in row.items() if k != "elapsed_s"} for row in csv.DictReader(handle)])
    return found


def main() -> None:
    args = parse_sizes(__doc__, {"seeds": ("0-3", "0-1", "the runs' seeds"),
                                 "generations": (4, 1, "generations per run"),
                                 "offspring": (200, 20, "gp.offspring"),
                                 "validation_trials": (100, 5, "evolution.validation.trials, the runs' final validation")})
    seeds = parse_seeds(args.seeds)
    # No stop on success: every run does the same work, so the ratio measures the pool.
    overrides = {"evolution.generations": args.generations, "gp.offspring": args.offspring,
                 "evolution.stop_on_success": False, "evolution.validation.trials": args.validation_trials}
    with tempfile.TemporaryDirectory() as tmp:
        one = timed_sweep(Path(tmp) / "one", seeds, overrides, 1)
        print(f"1 worker : {len(seeds)} runs of maze1 in {one:.1f} s")
        two = timed_sweep(Path(tmp) / "two", seeds, overrides, 2)
        print(f"2 workers: {len(seeds)} runs of maze1 in {two:.1f} s")
        same = logs(Path(tmp) / "one") == logs(Path(tmp) / "two")
        print(f"same runs on 1 and 2 workers: {'yes' if same else 'NO'}")
    print(f"speed-up 2 workers vs 1: {one / two:.2f}")


if __name__ == "__main__":
    main()
