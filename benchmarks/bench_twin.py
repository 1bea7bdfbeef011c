"""The MuJoCo twin's speed: what one gait cycle costs on one core.

Walks each behaviour for ``--cycles`` cycles (the walker as the gait
measurements and episodes use it: leg boards, servo slewing, physics, frame
callbacks) and times it in CPU seconds of this process (one core), then times
the same number of bare ``mj_step`` calls, the physics floor. Prints the cost
per cycle, its real-time factor, the floor, and last the key figure: ms per
cycle (the issue's target: <= 40 ms, 20x real time).

    python benchmarks/bench_twin.py [--cycles N] [--quick]
"""

from __future__ import annotations

import argparse
import time

from dogbot.twin.gaits import measure
from dogbot.twin.model import build_model
from dogbot.twin.settings import TwinSettings
from dogbot.twin.walker import Walker
from dogbot.vocabulary import ACTIONS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=50, help="cycles per behaviour")
    parser.add_argument("--quick", action="store_true", help="a few cycles (CI)")
    args = parser.parse_args()
    cycles = 3 if args.quick else args.cycles
    settings = TwinSettings()
    model = build_model(settings)
    start = time.process_time()
    gaits = measure(settings, cycles=cycles, seeds=1, model=model)
    seconds = time.process_time() - start
    walked = sum(len(g.cycles) + 1 for g in gaits.values())  # + the warm-up cycle of each
    walker = Walker(model)
    walker.reset(0)
    begin = walker.time
    for _ in range(cycles):
        walker.cycle("FORW")
    simulated = (walker.time - begin) / cycles
    mujoco = walker.mj
    steps = round(simulated / model.model.opt.timestep) * walked
    start = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(walker.model, walker.data)
    floor = time.process_time() - start
    per_cycle = seconds / walked
    print(f"{walked} cycles of {', '.join(ACTIONS)}: {seconds:.2f} CPU s, {simulated:.2f} s simulated per cycle")
    print(f"real-time factor {simulated / per_cycle:.1f}x; physics floor (bare mj_step) {floor / walked * 1000:.1f} ms per cycle")
    print(f"one gait cycle: {per_cycle * 1000:.1f} ms on one core (target <= 40 ms)")


if __name__ == "__main__":
    main()
