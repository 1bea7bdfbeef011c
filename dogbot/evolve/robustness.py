"""Robustness inside a run: the stopping rule and the validation of its records.

A program that reaches the goal in all its evolution trials is a candidate.
With ``evolution.stop_on_success`` the run is solved, and stops, only when a
candidate also passes ``evolution.validation`` on fresh seeds. Candidates are
screened best first; each distinct behaviour at most once per run, its verdict
kept in the checkpoint (``RunState.validated``) so that a resumed run makes the
same decisions. When the run ends, the best program and every hall-of-fame
entry get a full ``validation`` block. A maze family's share of test mazes
(``min_mazes``, None for mazes from files: every maze must pass) goes with it.
With ``evolution.best_by: validation`` an unsolved run's best is then the one of
those records that did best in its validation (``best_by_validation``).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import Any

from dogbot.config import ValidationConfig
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.validation import DEFAULT_VALIDATION_SEED, Progress, screen, validate_all
from dogbot.experiment import Experiment


def key_json(key: tuple[str, tuple[str, ...]]) -> list[Any]:
    """A behaviour key as JSON: its kind, then its table or tokens."""
    kind, payload = key
    return [kind, *payload]


def key_from_json(data: Sequence[Any]) -> tuple[str, tuple[str, ...]]:
    return (str(data[0]), tuple(str(x) for x in data[1:]))


class StoppingRule:
    def __init__(self, experiments: Sequence[Experiment], settings: ValidationConfig, min_mazes: float | None = None):
        self.experiments = list(experiments)
        self.settings = settings
        self.min_mazes = min_mazes

    @staticmethod
    def screened(state: RunState) -> set[tuple[str, tuple[str, ...]]]:
        """The behaviour keys this run has screened already."""
        return {key_from_json(v["key"]) for v in state.validated}

    def screen(self, state: RunState, key: Hashable, generation: int,
               entry: dict[str, Any] | None = None) -> dict[str, Any] | None:
        """Screen a new candidate and remember the verdict; its validation block when it passes.
        ``entry``: the candidate's record, kept with the verdict (for ``finalists``)."""
        settings = self.settings
        result, episodes = screen(self.experiments, key, settings.trials, settings.min_rate, seed=DEFAULT_VALIDATION_SEED,
                                  min_mazes=1.0 if self.min_mazes is None else self.min_mazes)
        block = result.to_json(settings.min_rate, self.min_mazes) if result is not None else None
        verdict = {"key": key_json(key), "generation": generation, "passed": block is not None,  # type: ignore[arg-type]
                   "episodes": episodes, "validation": block}
        if entry is not None:
            verdict["entry"] = {k: v for k, v in entry.items() if k != "validation"}
        state.validated.append(verdict)
        return block


def validate_records(
    state: RunState,
    experiments: Sequence[Experiment],
    settings: ValidationConfig,
    key_of: Callable[[list[str]], Hashable],
    workers: int = 1,
    progress: Progress | None = None,
    min_mazes: float | None = None,
) -> bool:
    """Give the best program, every hall-of-fame entry and every finalist its ``validation`` block
    (reusing a full block the stopping rule already has). Returns whether any entry changed.
    ``progress``: told how many of the episodes are done (``validate_all``)."""
    entries = [e for e in [state.best, *state.hall_of_fame, *state.finalists]
               if e is not None and e.get("validation") is None]
    if not entries:
        return False
    keys = [key_of(e["program"]) for e in entries]
    known = {}
    for verdict in state.validated:
        if verdict["validation"] is not None:
            known[tuple(verdict["key"])] = verdict["validation"]
    missing = list(dict.fromkeys(k for k in keys if tuple(key_json(k)) not in known))  # type: ignore[arg-type]
    results = validate_all(experiments, missing, settings.trials, seed=DEFAULT_VALIDATION_SEED, workers=workers,
                           progress=progress)
    for key, result in zip(missing, results):
        known[tuple(key_json(key))] = result.to_json(settings.min_rate, min_mazes)  # type: ignore[arg-type]
    for entry, key in zip(entries, keys):
        entry["validation"] = known[tuple(key_json(key))]  # type: ignore[arg-type]
    return True


def finalists(state: RunState, count: int) -> list[dict[str, Any]]:
    """The ``count`` screened candidates that survived the most validation episodes before the
    stopping rule turned them away (earlier generations first among equals), leaving out the
    behaviours the hall of fame already holds: as hall-of-fame entries, unvalidated.

    Why: screening tries each maze in turn and stops at the failure that makes the gate
    unreachable, so the episodes a candidate survived rank it on the validation mazes, where
    the hall of fame ranks on a few training trials. A candidate that fails the strict gate
    narrowly can still be the run's most general program, and drop out of the hall of fame, or
    never enter it. The training best is not left out: it can have left the hall of fame (its
    pooled record changes, the best's stays), and then takes one of the places, so one
    survivor fewer is validated. Leaving it out could change the picks of the runs the shipped
    generalist config was measured with."""
    held = {tuple(e["key"]) for e in state.hall_of_fame}
    kept = [v for v in state.validated if v.get("entry") is not None and not v["passed"] and tuple(v["key"]) not in held]
    order = sorted(range(len(kept)), key=lambda i: (-kept[i]["episodes"], kept[i]["generation"], i))
    return [{**kept[i]["entry"], "key": kept[i]["key"]} for i in order[:count]]


def validation_rank(block: dict[str, Any]) -> tuple[bool, int, float]:
    """Larger is better: passed, then the mazes passed (at the block's own ``min_rate``),
    then the share of all validation episodes that reached the goal."""
    min_rate = block.get("min_rate", 1.0)
    return (bool(block.get("passed")), sum(m["rate"] >= min_rate for m in block["mazes"]), block["rate"])


def best_by_validation(state: RunState) -> bool:
    """Make an unsolved run's best the validated record (its best, a hall-of-fame entry or
    a finalist) with the highest ``validation_rank``; the training best wins ties. Returns whether the
    best changed. A solved run keeps its winner.

    Why: a record's training figures rest on a few trials in the mazes of its generations
    (the generalist: 6 episodes in 2 mazes), its validation on many more in mazes it never
    trained on (400 in 40), so validation tells programs apart far better. This is choosing
    on the validation mazes, so a program's figure in them is no longer unbiased: report it
    in mazes after them (``dogbot validate --skip-mazes``)."""
    if state.solved is not None or state.best is None:
        return False
    records = [state.best, *state.hall_of_fame, *state.finalists]
    if any(r.get("validation") is None for r in records):
        return False
    chosen = max(records, key=lambda r: validation_rank(r["validation"]))  # the first of equals
    if chosen is state.best:
        return False
    state.best = {k: v for k, v in chosen.items() if k != "key"}  # a best entry has no key
    return True
