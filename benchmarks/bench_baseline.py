"""What a learning baseline costs: ``dogbot baseline qlearning maze1 --episodes 3000`` on one core.

Runs the command's library call twice in this process: as the command runs
(it stops once its greedy table passes validation), then with
``evolution.stop_on_success=false`` so that the whole budget of 3000 episodes
is spent. Prints each run's episodes, CPU seconds (this process, one core:
other load on the machine does not count) and wall seconds; the key figure,
the CPU seconds of the whole 3000-episode budget (target <= 120 s), comes last.

    python benchmarks/bench_baseline.py [--quick]

``--quick`` (CI) spends 300 episodes.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from dogbot.baseline.run import advance, prepare


def timed(episodes: int, out: Path, overrides: dict[str, object]) -> tuple[int, float, float, str]:
    cpu, wall = time.process_time(), time.perf_counter()
    state = advance(prepare("qlearning", "maze1", episodes=episodes, out=out, overrides=overrides))
    return state.episodes, time.process_time() - cpu, time.perf_counter() - wall, state.finished


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="300 episodes (CI)")
    args = parser.parse_args()
    budget = 300 if args.quick else 3000
    with tempfile.TemporaryDirectory() as tmp:
        episodes, cpu, wall, finished = timed(budget, Path(tmp) / "as-run", {})
        print(f"as the command runs: {episodes} episodes ({finished}), {cpu:.1f} CPU s, {wall:.1f} s wall")
        episodes, cpu, wall, finished = timed(budget, Path(tmp) / "whole", {"evolution.stop_on_success": False})
        print(f"whole budget: {episodes} episodes, {cpu:.1f} CPU s, {wall:.1f} s wall, "
              f"{episodes / cpu:.0f} episodes per CPU second")
    print(f"qlearning maze1, {budget} episodes: {cpu:.1f} CPU s on one core (target <= {120 * budget // 3000} s)")


if __name__ == "__main__":
    main()
