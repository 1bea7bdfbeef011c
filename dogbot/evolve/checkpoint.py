"""The run's state between generations, as JSON (never pickle), written atomically.

A checkpoint is written after every generation has been bred, before the next
one is evaluated, so a run killed at any moment resumes from the last
completed generation and recomputes exactly what it lost.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

import pydantic

from dogbot.atomic import write_json
from dogbot.errors import ConfigError
from dogbot.evolve.logrow import LogRow
from dogbot.evolve.scoring import Evaluation
from dogbot.programfile import ReadBack, ValidationBlock
from dogbot.sim.simulator import MODEL_VERSION
from dogbot.validation import Schema, config_error_from, describe, read_json

CHECKPOINT_VERSION = 1


@dataclass
class RunState:
    generation: int  # the generation to evaluate next
    population: list[list[str]]  # token lists
    rng_state: list[Any]  # random.Random.getstate(), as JSON
    log: list[dict[str, Any]] = field(default_factory=list)
    hall_of_fame: list[dict[str, Any]] = field(default_factory=list)
    best: dict[str, Any] | None = None
    solved: dict[str, Any] | None = None
    finished: str = ""  # why the run ended ("solved", "generations"), or "" while it runs
    elapsed: float = 0.0  # seconds of evolution before this checkpoint
    novelty: dict[str, Any] | None = None  # the novelty archive, when selection is novelty
    # Candidates screened by the stopping rule, in order: key, generation, passed, episodes, validation.
    validated: list[dict[str, Any]] = field(default_factory=list)
    # evolution.memory: the pooled record of every behaviour in the population just evaluated.
    memory: list[dict[str, Any]] = field(default_factory=list)
    # evolution.finalists: screened candidates validated in full when the run ended, as entries.
    finalists: list[dict[str, Any]] = field(default_factory=list)

    def rng(self) -> random.Random:
        rng = random.Random()
        version, internal, gauss = self.rng_state
        rng.setstate((version, tuple(internal), gauss))
        return rng

    @staticmethod
    def rng_to_json(rng: random.Random) -> list[Any]:
        version, internal, gauss = rng.getstate()
        return [version, list(internal), gauss]


def save(path: Path, state: RunState) -> None:
    write_json(path, {"checkpoint_version": CHECKPOINT_VERSION, "simulator_model": MODEL_VERSION, **asdict(state)})


def check_simulator_model(data: dict[str, Any], path: Path, to_resume: bool = True) -> None:
    """Refuse to go on with a run the simulator has changed under: its remaining generations would
    walk other trajectories than its first, so the resumed run would equal no uninterrupted one.
    Checkpoints from before the field (8aca514: model 3 or earlier, or the first model-4 runs) have
    none, and are refused too: which model made them is not known. Read only for
    its figures (``to_resume`` false: a report), any model's run is taken as it is."""
    found = data.pop("simulator_model", None)
    if to_resume and found != MODEL_VERSION:
        made = f"simulator model {found}" if found is not None else "an unrecorded simulator model"
        raise ConfigError(f"made with {made}, this is model {MODEL_VERSION}: resumed, its generations would walk "
                          "other trajectories; resume it with the dogbot that made it", source=path, key="simulator_model")


def load(path: Path, to_resume: bool = True) -> RunState:
    data = read_json(path, missing="no checkpoint here: not a run folder, or the run never started")
    return parse(data, path, to_resume)


def parse(data: Any, path: Path, to_resume: bool = True) -> RunState:
    """The run state in ``data``, read from ``path`` (named in errors), checked before it is trusted."""
    if not isinstance(data, dict):
        raise ConfigError(f"expected a JSON object (a dogbot checkpoint), got {describe(data)}", source=path)
    if data.get("checkpoint_version") != CHECKPOINT_VERSION:
        found = data.get("checkpoint_version")
        raise ConfigError(f"unsupported version {found!r}, expected {CHECKPOINT_VERSION}", source=path, key="checkpoint_version")
    data.pop("checkpoint_version")
    check_simulator_model(data, path, to_resume)
    try:
        _CheckpointSchema.model_validate(data)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path) from None
    return RunState(**data)


# -- the schema a checkpoint must follow before it is trusted ---------------------
class _Confirmation(Schema):
    trials: int = pydantic.Field(ge=0)
    reached_goal: int = pydantic.Field(ge=0)


class _MazeFigures(ReadBack):
    rate: float = pydantic.Field(ge=0, le=1)


class RunBlock(ValidationBlock):
    """A validation block in a checkpoint, checked as far as the run reads it back: the
    stopping rule's verdicts, ``best_by: validation``'s ranking (per-maze rates) and the summary."""

    mazes: list[_MazeFigures] = pydantic.Field(min_length=1)


class _Record(Schema):
    trials: int = pydantic.Field(ge=1)
    goals: int = pydantic.Field(ge=0)
    fitness_sum: float


class _Remembered(_Record):
    key: list[str] = pydantic.Field(min_length=2)


class Entry(Schema):
    """A program entry of a run's state: best, solved, the hall of fame (a baseline's too)."""

    program: list[str] = pydantic.Field(min_length=1)
    text: str
    size: int
    generation: int = pydantic.Field(ge=0)
    evaluation: Evaluation
    key: list[str] | None = None  # hall-of-fame entries: the behaviour key, its kind first
    mazes: list[int] | None = None  # a maze family: the seeds of the mazes its trials ran in
    confirmation: _Confirmation | None = None
    validation: RunBlock | None = None
    record: _Record | None = None  # evolution.memory: the pooled record it was ranked on


class _FameEntry(Entry):
    key: list[str] = pydantic.Field(min_length=2)  # the hall of fame is kept by behaviour


class Verdict(Schema):
    """One verdict of the stopping rule."""

    key: list[str] = pydantic.Field(min_length=2)
    generation: int = pydantic.Field(ge=0)
    passed: bool
    episodes: int = pydantic.Field(ge=1)
    validation: RunBlock | None
    entry: Entry | None = None  # the candidate as a best would hold it (runs with evolution.finalists)


class _Novelty(Schema):
    threshold: float = pydantic.Field(gt=0)
    points: list[list[float]]

    @pydantic.field_validator("points")
    @classmethod
    def _one_length(cls, value: list[list[float]]) -> list[list[float]]:
        if len({len(point) for point in value}) > 1:
            raise ValueError("the archive's points differ in length")
        return value


class _CheckpointSchema(Schema):
    generation: int = pydantic.Field(ge=0)
    population: list[list[str]] = pydantic.Field(min_length=1)
    # random.Random.getstate(): version 3, 624 words of state plus the index, no gauss.
    rng_state: list[Any]
    log: list[LogRow]
    hall_of_fame: list[_FameEntry]
    best: Entry | None
    solved: Entry | None
    finished: Literal["", "solved", "generations"]
    elapsed: float = pydantic.Field(ge=0)
    novelty: _Novelty | None = None
    validated: list[Verdict] = []
    memory: list[_Remembered] = []
    finalists: list[_FameEntry] = []

    @pydantic.field_validator("log")
    @classmethod
    def _one_row_per_generation(cls, value: list[LogRow], info: pydantic.ValidationInfo) -> list[LogRow]:
        # The log is the run's history: a resume appends to it, and the report, the curves and
        # Koza's E count its rows as generations 0, 1, 2, ...
        for i, row in enumerate(value):
            if row.generation != i:
                raise ValueError(f"row {i} is for generation {row.generation}: the rows must be generations 0, 1, "
                                 "2, ... in order")
        generation = info.data.get("generation")
        if generation is not None and len(value) not in (generation, generation + 1):
            raise ValueError(f"{len(value)} rows, but a run at generation {generation} has logged "
                             f"{generation} (still running) or {generation + 1} (finished)")
        return value

    @pydantic.field_validator("finished")
    @classmethod
    def _finished_as_logged(cls, value: str, info: pydantic.ValidationInfo) -> str:
        # A generation is logged and, unless it ends the run, the next one bred (generation + 1).
        generation, log = info.data.get("generation"), info.data.get("log")
        if generation is None or log is None:
            return value
        if value and len(log) != generation + 1:
            raise ValueError(f"the run is finished ({value}) at generation {generation}, which its log has no row for")
        if not value and len(log) != generation:
            raise ValueError(f"the run is not finished, but its log has a row for generation {generation}, "
                             "which it has yet to evaluate")
        return value

    @pydantic.field_validator("rng_state")
    @classmethod
    def _mersenne_state(cls, value: list[Any]) -> list[Any]:
        ok = (
            len(value) == 3
            and value[0] == 3
            and isinstance(value[1], list)
            and len(value[1]) == 625
            and all(type(word) is int and 0 <= word < 2**32 for word in value[1])
            and value[1][-1] <= 624  # the last word is the position in the 624 words of state
            and (value[2] is None or isinstance(value[2], float))
        )
        if not ok:
            raise ValueError("not a random.Random state (version 3, 625 32-bit integers, gauss)")
        return value
