"""Whole maze episodes in the MuJoCo twin: what they cost, and how a program transfers from the simulator.

Run: ``python benchmarks/bench_twin_episodes.py [--program best.json] [--set KEY=VALUE]... [--quick]``.
The program is a shipped maze's reference program (dogbot.evolve.reference;
``--reference maze1``, the default, is the wall follower) in its shipped config
(configs/maze1.yaml), or a stored program (``--program``, its own config). It
prints, one figure per line:

- the cost of one twin episode on one core (``--episodes`` of them in this
  process, after the model is built: seconds per episode and per step), and
  how often each sensor reads touched in those episodes and in the
  simulator's on the same seeds;
- the transfer: the program's validation in the pymunk simulator and on the
  twin, side by side, on the same validation seeds (the twin's first
  ``--transfer`` episodes are exactly ``dogbot validate --body twin --trials 20``);
- last, the key figure: the wall time of a ``--trials``-episode twin validation
  on ``--workers`` workers (target: 100 episodes on 2 workers in <= 10 min).

``--quick`` (for CI) cuts everything to a few short episodes.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from dogbot.config import load_config, parse_settings, with_overrides
from dogbot.evolve.reference import REFERENCE_PROGRAMS, program_key
from dogbot.evolve.validation import Counts, validate, validation_seed
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.programfile import load_program
from dogbot.vocabulary import SENSORS, SIM, TWIN

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def _row(label: str, counts: Counts) -> str:
    low, high = counts.interval
    steps = "-" if counts.mean_steps is None else f"{counts.mean_steps:.1f}"
    return (f"{label}: {counts.successes}/{counts.trials} reach the goal ({counts.rate:.0%}, 95 % CI {low:.0%}-{high:.0%}), "
            f"mean steps to the goal {steps}, dead {counts.dead_share:.0%}, out of time {counts.time_share:.0%}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--program", type=Path, help="a best.json (default: a shipped maze's reference program)")
    parser.add_argument("--reference", choices=sorted(REFERENCE_PROGRAMS), default="maze1",
                        help="without --program: this maze's reference program in its shipped config")
    parser.add_argument("--episodes", type=int, default=3, help="episodes timed on one core")
    parser.add_argument("--trials", type=int, default=100, help="episodes of each validation")
    parser.add_argument("--transfer", type=int, default=20, help="the twin's rate is also given over its first N episodes")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--set", dest="settings", action="append", default=[], metavar="KEY=VALUE",
                        help="change the config (both bodies), e.g. twin.servo.deg_per_unit=0.72")
    parser.add_argument("--quick", action="store_true", help="a few short episodes (CI)")
    args = parser.parse_args()
    if args.program is not None:
        loaded = load_program(str(args.program))
        config, key, name = loaded.config, behaviour_key(loaded.tree, loaded.record["typing"]), str(args.program)
    else:
        tokens = REFERENCE_PROGRAMS[args.reference]
        config, key, name = load_config(CONFIGS / f"{args.reference}.yaml"), program_key(tokens), f"{args.reference}'s reference program"
    if args.settings:
        config = with_overrides(config, parse_settings(args.settings), "--set")
    if args.quick:
        config = config.model_copy(update={"episode": config.episode.model_copy(update={"max_steps": 4})})
        args.episodes, args.trials, args.transfer = 1, 2, 2
    sim, twin = (Experiment.from_config(config, body_kind=kind) for kind in (SIM, TWIN))
    changed = "".join(f"; {setting}" for setting in args.settings)
    print(f"program: {name}; maze {sim.maze.name}; at most {config.episode.max_steps} steps an episode{changed}")

    started = time.perf_counter()
    twin.body_for(0)
    print(f"twin model of the maze built in {time.perf_counter() - started:.2f} s (once per process)")
    steps, started, readings = 0, time.perf_counter(), []
    for trial in range(args.episodes):
        result = twin.run(controller_for(key), validation_seed(0, trial))
        steps += result.time
        readings += [s.after.sensors for s in result.trajectory]
    seconds = time.perf_counter() - started
    print(f"one twin episode on one core: {seconds / args.episodes:.2f} s "
          f"({args.episodes} episodes, {steps / args.episodes:.0f} steps each on average, {1000 * seconds / steps:.0f} ms a step)")
    sim_readings = [s.after.sensors for t in range(args.episodes) for s in sim.run(controller_for(key), validation_seed(0, t)).trajectory]
    for label, seen in (("simulator", sim_readings), ("twin", readings)):
        shares = ", ".join(f"{name} {sum(r[i] for r in seen) / max(len(seen), 1):.0%}" for i, name in enumerate(SENSORS))
        print(f"sensors touched after a step, {label} (the same {args.episodes} seeds): {shares}")

    in_sim = validate([sim], key, args.trials)
    print(_row(f"simulator, {args.trials} episodes", in_sim))
    started = time.perf_counter()
    on_twin = validate([twin], key, args.trials, workers=args.workers, trajectories=True)
    wall = time.perf_counter() - started
    first_n = min(args.transfer, args.trials)
    first = Counts.of(on_twin.episodes[:first_n])
    print(_row(f"twin, the first {first_n} episodes", first) + " (target: >= 80 % if the simulator passes)")
    print(_row(f"twin, {args.trials} episodes", on_twin))
    print(f"twin validation, {args.trials} episodes on {args.workers} workers: {wall:.1f} s "
          f"({wall / args.trials:.2f} s an episode; target for 100 on 2 workers: <= 600 s)")


if __name__ == "__main__":
    main()
