"""``dogbot baseline METHOD CONFIG`` as a library call: prepare, advance with progress, summarise.

Ctrl-C stops after the last round's checkpoint and says how to resume (PPO,
which keeps no learner state on disk, says that it cannot); the CLI turns the
resulting ``Interrupted`` into exit code 130.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from dogbot.baseline.run import advance, check_extra, prepare, restart_advice
from dogbot.baseline.state import BaselineState, can_resume
from dogbot.config import parse_settings
from dogbot.errors import Interrupted
from dogbot.evolve.validation import summary as validation_summary
from dogbot.interrupt import deferred_interrupts


class RoundReporter:
    """A bar over the episode budget on a terminal; one plain line per round otherwise."""

    def __init__(self, state: BaselineState, echo: Callable[[str], Any], console: Console | None = None):
        self.console = console or Console()
        self.echo = echo
        self.plain = not self.console.is_terminal
        self.progress = Progress(TextColumn("{task.fields[method]} round {task.fields[round]}"), BarColumn(),
                                 MofNCompleteColumn(), TextColumn("episodes  best {task.fields[best]}"),
                                 TimeElapsedColumn(), console=self.console, disable=self.plain)
        self.task = self.progress.add_task("baseline", total=state.budget, completed=state.episodes,
                                           method=state.method, round=state.round, best="-")

    def __enter__(self) -> "RoundReporter":
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def __call__(self, state: BaselineState, row: dict[str, Any]) -> None:
        best = f"{row['best']:.0f}"
        if self.plain:
            self.echo(f"{state.method} round {row['generation']}  {state.episodes}/{state.budget} episodes  "
                      f"best {best}  candidates {row['reached_goal']}  {row['elapsed_s']:.1f} s")
            return
        self.progress.update(self.task, completed=state.episodes, round=row["generation"], best=best)


def baseline_command(method: str, config_file: str | None, *, episodes: int | None, seed: int | None,
                     out: str | None, resume: str | None, quiet: bool, echo: Callable[[str], Any],
                     settings: Sequence[str] = ()) -> BaselineState:
    check_extra(method)
    overrides = parse_settings(settings)
    handle = None
    try:
        with deferred_interrupts():
            handle = prepare(method, config_file, episodes=episodes, seed=seed, out=out, resume=resume,
                             overrides=overrides)
            if quiet:
                state = advance(handle)
            else:
                echo(("resuming" if resume else "writing") + f" {handle.folder.path}/")
                with RoundReporter(handle.state, echo) as reporter:
                    state = advance(handle, reporter)
    except KeyboardInterrupt:
        if handle is None:
            raise Interrupted("interrupted before the run started") from None
        state = handle.state
        where = f"interrupted after {state.episodes} episodes"
        if not can_resume(state):
            raise Interrupted(f"{where}; a {method} run cannot resume: {restart_advice(handle.folder.path)}") from None
        raise Interrupted(f"{where}; checkpoint saved. Resume with: dogbot baseline {method} "
                          f"--resume {handle.folder.path}") from None
    echo(summary(state, str(handle.folder.path)))
    return state


def summary(state: BaselineState, folder: str) -> str:
    lines = []
    if state.finished == "solved":
        lines.append(f"solved after {state.solved['episodes']} episodes (round {state.solved['generation']}): "  # type: ignore[index]
                     "its program passes validation")
    else:
        lines.append(f"not solved: episode budget spent ({state.episodes} of {state.budget})")
    best = state.best
    if best is not None:
        validation = best.get("validation")
        robustness = f"; {validation_summary(validation)}" if validation else ""
        lines.append(f"best fitness {best['evaluation']['fitness']:.1f} (round {best['generation']}, "
                     f"{best['size']} nodes){robustness}:")
        lines.append(best["text"])
    lines.append(f"{state.episodes} episodes, {state.elapsed:.1f} s")
    lines.append(f"run folder: {folder}")
    return "\n".join(lines)
