"""``dogbot validate``: how often a stored program reaches the goal on fresh noise.

By default it runs the record's own maze and gait on the run's
``evolution.validation.trials`` seeds of the validation stream, so it
reproduces the record's ``validation`` block. ``--maze`` runs it in other
mazes, ``--set`` under a changed config (a gait the program was not evolved
with: the simulator-to-robot error), ``--out`` draws the fan of its paths.
``--program`` validates a hand-written program under ``--config`` instead.
``--family CONFIG`` runs it in that maze family's unseen test mazes
(dogbot.evolve.validate_family); a program evolved on a family gets its own.
``--record`` stores those figures in the program's best.json as its
``held_out`` block (dogbot.evolve.held_out), which ``dogbot report`` reads.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from dogbot.config import check_maze_exists, load_config, parse_settings, with_overrides
from dogbot.errors import UsageError
from dogbot.evolve import held_out
from dogbot.evolve.family import held_out_experiments
from dogbot.evolve.validate_family import family_config, family_lines, same_as_record
from dogbot.evolve.validation import Counts, ValidationResult, validate
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key
from dogbot.interrupt import deferred_interrupts
from dogbot.maze.model import Maze
from dogbot.programfile import load_program, program_from_text
from dogbot.resources import resolve_config
from dogbot.viz.draw import picture_format
from dogbot.viz.fan import FanPanel, fan_plot
from dogbot.vocabulary import TWIN


def validate_command(
    spec: str | None,
    *,
    program: str | None = None,
    config_file: str | None = None,
    trials: int | None = None,
    mazes: Sequence[str] = (),
    settings: Sequence[str] = (),
    out: str | None = None,
    workers: int | None = None,
    family: str | None = None,
    test_mazes: int | None = None,
    skip_mazes: int = 0,
    body_kind: str | None = None,
    record: bool = False,
    echo: Callable[[str], Any] = print,
) -> ValidationResult:
    """Validate the program in ``spec`` (a program file), or the hand-written ``program``
    (tokens, e.g. ``"IF_NOT SL FORW LEFT"``) under ``config_file`` (a path or a shipped name);
    in ``mazes``, in the test mazes of ``family``, or in the program's own maze(s).
    ``record``: store the family figures in the program's best.json (its held-out block).
    ``body_kind``: the simulator or the twin; by default the body its config validates on
    (``evolution.validation.body``), so a run's own verdict is what it reproduces."""
    if family is not None and mazes:
        raise UsageError("--maze and --family both choose the mazes; give one", source="--family")
    if record and program is not None:
        raise UsageError("writes into a run's best.json: give BEST, not --program", source="--record")
    if out is not None:
        picture_format(out)  # refused before the episodes run, not after
    overrides = parse_settings(settings)
    if program is None:
        assert spec is not None
        loaded = load_program(spec)
        label, config_source, key_prefix = loaded.source, loaded.file, "config."
    else:
        assert config_file is not None
        config_path = resolve_config(config_file)
        given = load_config(config_path)
        if not mazes and family is None and given.family is None and "maze" not in overrides:
            check_maze_exists(given, config_path)  # the config's problem, not --program's
        loaded = program_from_text(program, given)
        label = f"{' '.join(loaded.record['program'])} (with {config_file})"
        config_source, key_prefix = str(config_path), ""
    if loaded.note:
        echo(loaded.note)
    in_family = family is not None or (loaded.config.family is not None and not mazes)
    if record:
        if not in_family:
            raise UsageError("records a maze family's figures: give --family CONFIG", source="--record")
        record_file = held_out.check_recordable(loaded.file, loaded.entry is not None)
    if in_family:  # --maze: those mazes instead
        config = family_config(loaded.config, family)
    else:
        if test_mazes is not None:
            raise UsageError("counts a maze family's test mazes: give --family CONFIG", source="--mazes")
        if skip_mazes:
            raise UsageError("skips a maze family's test mazes: give --family CONFIG", source="--skip-mazes")
        # --set maze=... replaces the maze as --maze does: the record's own maze file is not needed.
        config = loaded.config if "maze" in overrides and not mazes else loaded.maze_config(mazes)
    config = with_overrides(config, overrides, "--set") if overrides else config
    body_kind = body_kind or config.evolution.validation.body
    if in_family:
        experiments = held_out_experiments(config, test_mazes or config.evolution.validation.mazes, body_kind, skip_mazes,
                                           source=str(family) if family is not None else config_source,
                                           key_prefix="" if family is not None else key_prefix)
    else:  # every maze, each on its own
        experiments = Experiment.from_config(config, config_source, key_prefix, body_kind).per_maze()
    settings_ = config.evolution.validation
    n = trials or settings_.trials
    key = behaviour_key(loaded.tree, loaded.record["typing"])
    changed = ", ".join(f"{k}={v}" for k, v in overrides.items())
    after = f" after the first {skip_mazes}" if skip_mazes else ""
    where = f" in {len(experiments)} test mazes{after} ({config.family.describe()})" if config.family else ""
    on = " on the MuJoCo twin" if body_kind == TWIN else ""
    echo(f"validating {label}{on}: {n} fresh episodes per maze{where}" + (f", with {changed}" if changed else ""))
    with deferred_interrupts():
        result = validate(experiments, key, n, workers=workers or config.evaluation.workers or 1,
                          trajectories=out is not None)
    stored = loaded.record.get("validation")
    if config.family is not None:
        for line in family_lines(result, settings_.min_rate, settings_.min_mazes, _row):
            echo(line)
        # The record's validation ran on the body its config names.
        same_run = family is None and not overrides and body_kind == settings_.body and not skip_mazes
        verdict = same_as_record(stored, result, settings_.min_rate) if same_run else None
        if verdict:
            echo(verdict)
        if record:
            held_out.record(record_file, result.to_json(settings_.min_rate, settings_.min_mazes),
                            held_out.test_entry(config, n, skip_mazes, overrides, body_kind), loaded.record["program"])
            echo(f"recorded in {record_file} ({held_out.KEY})")
    else:
        for line in report_lines(result, settings_.min_rate):
            echo(line)
    # The record's validation ran on the body its config names.
    if (stored and body_kind == settings_.body and not config.family and not mazes and not overrides
            and stored.get("trials") == result.trials and stored.get("seed") == result.seed):
        same = stored.get("successes") == result.successes
        echo(("reproduces" if same else "DIFFERS from") + f" the record's validation ({stored.get('successes')}/{stored['trials']})")
    if out is not None:
        echo(f"wrote {fan_plot(fan_panels([x.maze for x in experiments], result), out, settings)}")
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
