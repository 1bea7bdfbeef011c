"""The brain board's figures: EEPROM bytes, latency from a sensor change to the first strobe, brain-sim speed.

    python benchmarks/bench_brain.py [--quick]

* EEPROM: the firmware, the data (limits and gait tables), a strict program
  (always its 16-byte table), the largest loose program that fits among
  seeded random ones, and a lower bound for the largest the depth limit allows.
* Latency: E cycles from the end of a cycle (the legs' BUSY falls and the new
  contacts are on PC5..PC0) to the first strobe of the next behaviour, the
  worst over every reading for the largest fitting loose program and a strict
  one, run in the emulator.
* Speed: wall time of one 100-step brain-sim episode of maze 1 against the
  plain simulator's, in alternating rounds; printed last.
"""

from __future__ import annotations

import dataclasses
import random
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from deap import gp  # noqa: E402
from sizes import parse_sizes  # noqa: E402

from dogbot.brain.compile import code_size  # noqa: E402
from dogbot.brain.emulator import BrainChooser, BrainSimBody  # noqa: E402
from dogbot.brain.image import Firmware, build_image  # noqa: E402
from dogbot.config import load_config  # noqa: E402
from dogbot.episode.runner import run_episode  # noqa: E402
from dogbot.experiment import Experiment  # noqa: E402
from dogbot.gp.generate import gen_full, gen_grow  # noqa: E402
from dogbot.gp.loose import LooseController  # noqa: E402
from dogbot.gp.primitives import make_pset  # noqa: E402
from dogbot.gp.table import TableController  # noqa: E402
from dogbot.gp.tokens import to_tokens  # noqa: E402
from dogbot.hardware import protocol as p  # noqa: E402
from dogbot.vocabulary import sensors_from_index  # noqa: E402

CONFIG = REPO / "configs" / "maze1.yaml"


def size(tokens: list[str], firmware: Firmware) -> int:
    return code_size(tokens, reading=firmware.symbols["reading"], turns=firmware.symbols["TURNS"])


def largest_fitting_loose(firmware: Firmware, room: int, tries: int) -> list[str]:
    rng = random.Random(0)
    pset = make_pset("loose")
    best: list[str] = []
    for _ in range(tries):
        tokens = to_tokens(gp.PrimitiveTree(gen_grow(pset, 2, 8, rng)))
        if len(tokens) > len(best) and size(tokens, firmware) <= room:
            best = tokens
    return best


def worst_latency(image, experiment: Experiment, readings: int) -> int:  # type: ignore[no-untyped-def]
    """One reading per step (so deviate turns vary too): the first ``readings`` of all 64 in a shuffled order."""
    body = BrainSimBody(image, experiment.make_body())
    body.reset(0)
    chooser = BrainChooser(body)
    order = list(range(64))
    random.Random(1).shuffle(order)
    for reading in order[:readings]:
        action = chooser(sensors_from_index(reading))
        body.step(action)
    body.halt()
    return max(body.latencies)


def main() -> None:
    args = parse_sizes(__doc__, {"tries": (3000, 100, "random loose programs searched for the largest that fits"),
                                 "readings": (64, 8, "sensor readings tried for the worst latency (of 64)"),
                                 "steps": (100, 10, "steps of the timed episode"),
                                 "rounds": (3, 1, "alternating timing rounds")})
    firmware = Firmware.load()
    config = load_config(CONFIG)
    limits = config.episode.limits()
    room = p.EEPROM_SIZE - firmware.size - p.D_PROGRAM
    strict = build_image("strict", ("FORW", "LEFT", "RIGHT", "BACK") * 16, limits, firmware=firmware)
    loose_tokens = largest_fitting_loose(firmware, room, args.tries)
    loose = build_image("loose", loose_tokens, limits, firmware=firmware)
    full = to_tokens(gp.PrimitiveTree(gen_full(make_pset("loose"), config.gp.max_depth, config.gp.max_depth,
                                                random.Random(0))))
    print(f"firmware: {firmware.size} bytes; limits and gait tables: {p.D_PROGRAM} bytes; room for a program: {room}")
    print(f"strict program: {strict.program_bytes} bytes (image {strict.used} of {p.EEPROM_SIZE})")
    print(f"largest fitting loose program of {args.tries} random ones: {len(loose_tokens)} nodes, "
          f"{loose.program_bytes} bytes (image {loose.used}), "
          f"{'with' if not LooseController(loose_tokens).stateless else 'without'} deviate actions")
    print(f"largest loose program at the depth limit {config.gp.max_depth}: {len(full)} nodes, "
          f"at least {size(full, firmware)} bytes: refused")
    experiment = Experiment.from_config(load_config(CONFIG, {"episode.max_steps": 64, "episode.dead_repeats": 64}))
    for name, image in (("strict", strict), ("loose", loose)):
        cycles = worst_latency(image, experiment, args.readings)
        print(f"worst latency, cycle end to first strobe, {name}: {cycles} E cycles ({cycles / p.E_CLOCK_HZ * 1e6:.0f} us)")
    experiment = Experiment.from_config(config)
    limits = dataclasses.replace(limits, max_steps=args.steps)
    tables = {"brain-sim": [], "simulator": []}
    for _ in range(args.rounds):
        body = BrainSimBody(strict, experiment.make_body())
        start = time.perf_counter()
        result = run_episode(BrainChooser(body), body, limits, referee=body.sim, seed=5)
        tables["brain-sim"].append(time.perf_counter() - start)
        start = time.perf_counter()
        sim = experiment.make_body()
        run_episode(TableController(("FORW", "LEFT", "RIGHT", "BACK") * 16), sim, limits, referee=sim, seed=5)
        tables["simulator"].append(time.perf_counter() - start)
    print(f"simulator episode: {min(tables['simulator']):.2f} s")
    print(f"one {result.time}-step brain-sim episode: {min(tables['brain-sim']):.2f} s")


if __name__ == "__main__":
    main()
