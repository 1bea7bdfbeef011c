"""``dogbot validate``: how often a stored program reaches the goal on fresh noise.

By default it runs the record's own maze and gait on the run's
``evolution.validation.trials`` seeds of the validation stream, so it
reproduces the record's ``validation`` block. ``--maze`` runs it in other
mazes, ``--set`` under a changed config (a gait the program was not evolved
with: the simulator-to-robot error), ``--out`` draws the fan of its paths.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from dogbot.config import parse_settings, with_overrides
from dogbot.evolve.validation import Counts, ValidationResult, validate
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key
from dogbot.interrupt import deferred_interrupts
from dogbot.maze.model import Maze
from dogbot.programfile import load_program
from dogbot.viz.fan import FanPanel, fan_plot
from dogbot.vocabulary import SIM, TWIN


def validate_command(
    spec: str,
    *,
    trials: int | None = None,
    mazes: Sequence[str] = (),
    settings: Sequence[str] = (),
    out: str | None = None,
    workers: int | None = None,
    body_kind: str = SIM,
    echo: Callable[[str], Any] = print,
) -> ValidationResult:
    loaded = load_program(spec)
    if loaded.note:
        echo(loaded.note)
    overrides = parse_settings(settings)
    config = with_overrides(loaded.config, overrides, "--set") if overrides else loaded.config
    if mazes:
        # Another maze: the record's sha256 belongs to its own maze.
        configs = [config.model_copy(update={"maze": str(Path(m)), "maze_sha256": None}) for m in mazes]
        experiments = [Experiment.from_config(c, source=m, body_kind=body_kind) for c, m in zip(configs, mazes)]
    else:
        # Every maze of the record's run, each on its own.
        experiments = Experiment.from_config(config, loaded.source.partition("#")[0], "config.", body_kind).per_maze()
    settings_ = config.evolution.validation
    n = trials or settings_.trials
    key = behaviour_key(loaded.tree, loaded.record["typing"])
    changed = ", ".join(f"{k}={v}" for k, v in overrides.items())
    on = " on the MuJoCo twin" if body_kind == TWIN else ""
    echo(f"validating {loaded.source}{on}: {n} fresh episodes per maze" + (f", with {changed}" if changed else ""))
    with deferred_interrupts():
        result = validate(experiments, key, n, workers=workers or config.evaluation.workers or 1,
                          trajectories=out is not None)
    for line in report_lines(result, settings_.min_rate):
        echo(line)
    stored = loaded.record.get("validation")
    # The record's validation ran in the simulator.
    if stored and body_kind == SIM and not mazes and not overrides and stored.get("trials") == result.trials and stored.get("seed") == result.seed:
        same = stored.get("successes") == result.successes
        echo(("reproduces" if same else "DIFFERS from") + f" the record's validation ({stored.get('successes')}/{stored['trials']})")
    if out is not None:
        echo(f"wrote {fan_plot(fan_panels([x.maze for x in experiments], result), out)}")
    return result


def _row(label: str, counts: Counts) -> str:
    low, high = counts.interval
    steps = "—" if counts.mean_steps is None else f"mean {counts.mean_steps:.1f}, median {counts.median_steps:g}"
    return (f"{label}: {counts.successes}/{counts.trials} reach the goal ({counts.rate:.0%}, 95 % CI {low:.0%}–{high:.0%}); "
            f"steps to the goal {steps}; ended dead {counts.dead_share:.0%}, out of time {counts.time_share:.0%}")


def report_lines(result: ValidationResult, min_rate: float) -> list[str]:
    """One row per maze, then all mazes together when there are several, then the verdict."""
    lines = [_row(m.name, m) for m in result.mazes]
    if len(result.mazes) > 1:
        lines.append(_row("all mazes", result))
    where = " on every maze" if len(result.mazes) > 1 else ""
    verdict = "passes" if result.passes(min_rate) else "fails"
    lines.append(f"{verdict} validation (at least {min_rate:.0%} of the episodes{where}; "
                 f"seed {result.seed}, stream {result.stream})")
    return lines


def fan_panels(mazes: Sequence[Maze], result: ValidationResult) -> list[FanPanel]:
    """The fan's panels from a validation run made with ``trajectories=True``."""
    if not result.episodes or any(e.path is None for e in result.episodes):
        raise ValueError("the fan needs a validation run with trajectories")
    return [
        FanPanel(maze, [(e.path, e.stop_reason) for e in result.episodes if e.maze == m],
                 result.mazes[m].successes, result.mazes[m].trials, result.mazes[m].interval)
        for m, maze in enumerate(mazes)
    ]
