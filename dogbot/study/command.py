"""``dogbot sweep`` as a library call: plan, run (locally or on a Dask cluster), summarise."""

from __future__ import annotations

import shlex
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from dogbot.config import parse_settings
from dogbot.evolve.backends import check_scheduler_address
from dogbot.evolve.pool import capped_workers, default_workers
from dogbot.study.seeds import format_seeds
from dogbot.study.sweep import SweepError, plan_sweep, start_manifest


def default_out(config_files: Sequence[str]) -> Path:
    """Stable (no timestamp), so the same command run again continues the same sweep."""
    return Path("runs") / ("sweep-" + "-".join(Path(f).stem for f in config_files))


def sweep_command(
    config_files: Sequence[str],
    *,
    seeds: list[int],
    out: str | None,
    workers: int | None,
    settings: Sequence[str] = (),
    generations: int | None = None,
    scheduler: str | None = None,
    quiet: bool = False,
    echo: Callable[[str], Any],
) -> None:
    overrides = parse_settings(settings)
    flags = {"evolution.generations": generations} if generations is not None else {}
    folder = Path(out) if out else default_out(config_files)
    if scheduler:
        check_scheduler_address(scheduler)  # before sweep.json: a sweep that cannot start leaves nothing
    else:
        workers = capped_workers(workers, echo)
    plan = plan_sweep(config_files, seeds, folder, overrides, flags)
    again = _same_command(config_files, seeds, folder, settings, generations, scheduler, workers)
    start_manifest(plan)
    if scheduler:
        from dogbot.study.cluster import run_on_cluster

        result = run_on_cluster(plan, scheduler, again=again, show_progress=not quiet)
    else:
        from dogbot.study.execute import run_local

        result = run_local(plan, workers or default_workers(), again=again, show_progress=not quiet)
    echo(result.summary(folder))
    if result.errors:
        for error in result.errors:  # in full: an unexpected error's traceback says where
            echo(f"failed: {error}")
        first = result.errors[0]
        label, colon, message = first.partition(": ")
        lines = message.splitlines()  # a run's error ends in its reason; a pool's ("worker died") is one line
        reason = f"{label}: {lines[-1]}" if colon and lines else first
        more = f" (and {len(result.errors) - 1} more)" if len(result.errors) > 1 else ""
        raise SweepError(f"{reason}{more}; the other runs are saved. Continue with: {again}")


def _same_command(config_files: Sequence[str], seeds: list[int], out: Path, settings: Sequence[str],
                  generations: int | None, scheduler: str | None, workers: int | None = None) -> str:
    words = ["dogbot", "sweep", *config_files, "--seeds", format_seeds(seeds), "--out", str(out)]
    for item in settings:
        words += ["--set", item]
    if generations is not None:
        words += ["--generations", str(generations)]
    if scheduler:
        words += ["--scheduler", scheduler]
    elif workers is not None:
        words += ["--workers", str(workers)]
    return shlex.join(words)
