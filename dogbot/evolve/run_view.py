"""What a user sees while a run goes: a rich progress bar, plain lines, or nothing (--quiet).

On a terminal a bar redraws in place; when stdout is a file or a pipe (a log,
``| tee``) the bar would show nothing until the end, so each generation prints
one plain line instead. Both say the same: the generation just evaluated out
of the run's limit (generation 0 is the first, so a limit of 30 means 0..30),
and the best fitness found so far in the run, as the closing summary does.
"""

from __future__ import annotations

import shlex
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import (
    BarColumn,
    Progress,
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
        self.progress = Progress(
            TextColumn("gen {task.fields[gen]}/{task.fields[limit]}"),
            BarColumn(),
            TextColumn("best {task.fields[best]}  candidates {task.fields[goal]}  {task.fields[rate]} eval/s"),
            TimeElapsedColumn(),
            TextColumn("eta"),
            TimeRemainingColumn(),
            console=self.console,
            disable=self.plain,
        )
        self.task = self.progress.add_task("evolve", total=limit + 1, completed=done, gen=done - 1 if done else "-",
                                           limit=limit, best="-", goal=0, rate="-")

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
        self.progress.update(self.task, completed=row["generation"] + 1, **fields)


def summary(state: RunState, folder: str) -> str:
    """The closing lines: outcome, best fitness with its validation, the program as text,
    and the commands that look at the best program next."""
    lines = []
    last = state.log[-1] if state.log else None
    best = state.best
    validation = best.get("validation") if best is not None else None
    if state.finished == "solved":
        lines.append(f"solved in generation {state.solved['generation']}: its best candidate passes validation")  # type: ignore[index]
    elif state.finished:
        limit = f"generation limit reached ({last['generation'] if last else 0})"
        if validation is not None and validation.get("passed"):
            lines.append(f"solved: {limit}, and the best program passes validation")
        else:
            lines.append(f"not solved: {limit}; {_candidates(state)}")
    if best is not None:
        robustness = f"; {validation_summary(validation)}" if validation is not None else ""
        lines.append(f"best fitness {best['evaluation']['fitness']:.1f} (generation {best['generation']}, "
                     f"{best['size']} nodes){robustness}:")
        lines.append(best["text"])
    evaluations = sum(row["evaluations"] for row in state.log)
    hits = sum(row["cache_hits"] for row in state.log)
    lines.append(f"{evaluations} episodes evaluated, {hits} saved by the behaviour cache, {state.elapsed:.1f} s")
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
