"""What a user sees while a run goes: a rich progress bar, plain lines, or nothing (--quiet).

On a terminal a bar redraws in place; when stdout is a file or a pipe (a log,
``| tee``) the bar would show nothing until the end, so each generation prints
one plain line instead. Both say the same: the generation just evaluated out
of the run's limit (generation 0 is the first, so a limit of 30 means 0..30),
and the best fitness found so far in the run, as the closing summary does.
"""

from __future__ import annotations

import time
import shlex
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import (
    BarColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.validation import summary as validation_summary


def generation_fields(state: RunState, row: dict[str, Any]) -> dict[str, Any]:
    """The figures both views show after a generation."""
    previous = state.log[-2]["elapsed_s"] if len(state.log) > 1 else 0.0
    seconds = max(row["elapsed_s"] - previous, 1e-9)
    best = state.best["evaluation"]["fitness"] if state.best is not None else row["best"]
    return {"gen": row["generation"], "best": f"{best:.0f}", "goal": row["reached_goal"],
            "rate": f"{row['evaluations'] / seconds:.0f}"}


class ProgressReporter:
    """A progress bar over generations (plain lines when not on a terminal), with the best
    fitness so far, the generation's candidates and the evaluation speed. Candidates:
    programs that reached the goal in all their trials (a solution must also pass validation)."""

    def __init__(self, limit: int, done: int, console: Console | None = None,
                 echo: Callable[[str], Any] | None = None):
        """``limit``: evolution.generations (the last generation); ``done``: generations evaluated."""
        self.console = console or Console()
        self.limit = limit
        self.echo = echo or print
        self.plain = not self.console.is_terminal
        # One row per stage (the generations, then the validation), each with its own text in these columns.
        self.progress = Progress(
            TextColumn("{task.fields[stage]}"),
            BarColumn(),
            TextColumn("{task.fields[figures]}"),
            TimeElapsedColumn(),
            TextColumn("eta"),
            TimeRemainingColumn(),
            console=self.console,
            disable=self.plain,
        )
        self.task = self.progress.add_task("evolve", total=limit + 1, completed=done, **self._generation_text(
            {"gen": done - 1 if done else "-", "best": "-", "goal": 0, "rate": "-"}))
        self.validation: tuple[TaskID, float] | None = None  # its row and when it started
        self.quarters_told = 0  # plain lines: how many quarters of the validation were said

    def _generation_text(self, fields: dict[str, Any]) -> dict[str, str]:
        return {"stage": f"gen {fields['gen']}/{self.limit}",
                "figures": f"best {fields['best']}  candidates {fields['goal']}  {fields['rate']} eval/s"}

    def __enter__(self) -> "ProgressReporter":
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def __call__(self, state: RunState, row: dict[str, Any]) -> None:
        fields = generation_fields(state, row)
        if self.plain:
            self.echo(f"gen {fields['gen']}/{self.limit}  best {fields['best']}  candidates {fields['goal']}  "
                      f"{fields['rate']} eval/s  {row['elapsed_s']:.1f} s")
            return
        self.progress.update(self.task, completed=row["generation"] + 1, **self._generation_text(fields))

    def validating(self, done: int, total: int) -> None:
        """The end-of-run validation's progress (``validate_all``): a row of its own, or plain lines
        at the start, at each quarter and at the end."""
        if self.validation is None:
            self.validation = (self.progress.add_task("validate", total=total, stage="validate", figures=""),
                               time.perf_counter())
            if self.plain:
                self.echo(f"validating the best program and the hall of fame: {total} fresh episodes")
        task, started = self.validation
        figures = f"{done}/{total} episodes"
        if not self.plain:
            self.progress.update(task, completed=done, figures=figures)
            return
        quarter = 4 * done // total
        if done and quarter > self.quarters_told:
            self.quarters_told = quarter
            self.echo(f"validate {figures}  {time.perf_counter() - started:.1f} s")


def summary(state: RunState, folder: str, validation_s: float = 0.0, wall_s: float | None = None) -> str:
    """The closing lines: outcome, best fitness with its validation, the program as text, the time
    spent (evolving over all sessions of the run, validating at the end, and ``wall_s``, the
    command's), and the commands that look at the best program next."""
    lines = []
    last = state.log[-1] if state.log else None
    best = state.best
    validation = best.get("validation") if best is not None else None
    if state.finished == "solved":
        lines.append(f"solved in generation {state.solved['generation']}: its best candidate passes validation")  # type: ignore[index]
    elif state.finished:
        limit = f"generation limit reached ({last['generation'] if last else 0})"
        if validation is not None and validation.get("passed"):
            # Not "solved", which the report and the sweep keep for a run that stopped on a
            # candidate passing validation (the generation it did so is the run's result).
            lines.append(f"not stopped on a solution: {limit}, but the best program passes validation")
        else:
            lines.append(f"not solved: {limit}; {_candidates(state)}")
    if best is not None:
        robustness = f"; {validation_summary(validation)}" if validation is not None else ""
        # best.json does not say where it came from; a finalist is in no other file of the folder.
        finalist = ", a finalist: turned away by the stopping rule, chosen on its validation" \
            if any(f["program"] == best["program"] for f in state.finalists) else ""
        lines.append(f"best fitness {best['evaluation']['fitness']:.1f} (generation {best['generation']}, "
                     f"{best['size']} nodes{finalist}){robustness}:")
        lines.append(best["text"])
    evaluations = sum(row["evaluations"] for row in state.log)
    hits = sum(row["cache_hits"] for row in state.log)
    seconds = f"{evaluations} episodes evaluated, {hits} saved by the behaviour cache, in {state.elapsed:.1f} s"
    if validation_s:
        seconds += f"; validation {validation_s:.1f} s"
    if wall_s is not None:
        seconds += f"; wall time {wall_s:.1f} s"
    lines.append(seconds)
    lines.append(f"run folder: {folder}")
    if best is not None:
        program = shlex.quote(str(Path(folder) / "best.json"))
        lines.append(f"next: dogbot replay {program}    (its episode, step by step)")
        lines.append(f"      dogbot validate {program}    (on fresh noise seeds)")
    return "\n".join(lines)


def _candidates(state: RunState) -> str:
    """What the run found short of a solution."""
    screened = len(state.validated)
    if screened:
        return f"{screened} candidate(s) reached the goal in evolution but failed validation"
    if any(row["reached_goal"] for row in state.log):
        return "programs reached the goal in evolution, but none was validated as a solution"
    return "no program reached the goal in all its trials"
