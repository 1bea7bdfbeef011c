"""``dogbot evolve`` as a library call: prepare, advance with progress, summarise.

Ctrl-C stops after writing the checkpoint and says how to resume; the CLI
turns the resulting ``Interrupted`` into exit code 130.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from dogbot.config import parse_settings
from dogbot.errors import DogbotError, Interrupted
from dogbot.evolve.pool import capped_workers
from dogbot.evolve.run import advance, prepare
from dogbot.evolve.run_view import ProgressReporter, summary
from dogbot.interrupt import deferred_interrupts


def evolve_command(
    config_file: str | None,
    *,
    out: str | None,
    seed: int | None,
    generations: int | None,
    workers: int | None,
    resume: str | None,
    settings: Sequence[str] = (),
    scheduler: str | None = None,
    quiet: bool,
    echo: Callable[[str], Any],
) -> None:
    started = time.perf_counter()
    overrides = parse_settings(settings)
    handle = None
    try:
        with deferred_interrupts():
            handle = prepare(config_file, out=out, seed=seed, generations=generations, resume=resume,
                             overrides=overrides)
            for maze, file in zip(handle.experiment.mazes, handle.config.maze_files()):
                for warning in maze.warnings:
                    echo(f"Warning: {file}: {warning}")
            workers = capped_workers(workers or handle.config.evaluation.workers, echo) if not scheduler else workers
            try:
                if quiet:  # the summary alone (it names the folder too)
                    state = advance(handle, workers, scheduler=scheduler)
                else:
                    echo(("resuming" if resume else "writing") + f" {handle.folder.path}/")
                    total = handle.config.evolution.generations
                    with ProgressReporter(total, handle.state.generation, echo=echo) as reporter:
                        state = advance(handle, workers, reporter, scheduler=scheduler, validating=reporter.validating)
            except DogbotError:
                if handle.new and not handle.state.log:
                    handle.folder.discard()  # it failed to start (no scheduler, say): leave nothing half made
                raise
    except KeyboardInterrupt:
        if handle is None:
            raise Interrupted("interrupted before the run started") from None
        folder = handle.folder.path
        again = f"dogbot evolve --resume {folder}"
        raise Interrupted(f"interrupted; checkpoint saved at generation {handle.state.generation}. Resume with: {again}") from None
    echo(summary(state, str(handle.folder.path), handle.validation_s, time.perf_counter() - started))
