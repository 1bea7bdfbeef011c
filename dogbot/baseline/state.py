"""A baseline run's state between rounds, as JSON (never pickle), written atomically.

The same run folder as evolution's (``dogbot.evolve.runfolder``): config.yaml,
maze.yaml, log.csv (one row per round, in evolution's columns: ``generation``
is the round), best.json and checkpoint.json, this state. ``dogbot report``
tells a baseline's checkpoint from evolution's by its ``format``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import pydantic

from dogbot.atomic import write_json
from dogbot.errors import ConfigError
from dogbot.evolve.checkpoint import Entry, Verdict, check_simulator_model
from dogbot.evolve.logrow import LogRow
from dogbot.sim.simulator import MODEL_VERSION
from dogbot.validation import Schema, config_error_from, describe, read_json

FORMAT = "dogbot-baseline"
VERSION = 1
METHODS = ("random", "qlearning", "ppo")
RESUMABLE = ("random", "qlearning")  # PPO's model is not kept: SB3 saves it with cloudpickle


@dataclass
class BaselineState:
    method: str
    budget: int  # episodes allowed: training and the candidates' scoring (not validation)
    episodes: int = 0  # training episodes run, the candidates' evaluation episodes included (not validation)
    round: int = 0  # the round to run next
    learner: dict[str, Any] | None = None  # the method's own state at the last round's end (None: cannot resume)
    best: dict[str, Any] | None = None  # the best program so far, as an evolution entry
    solved: dict[str, Any] | None = None  # the entry that passed validation, with the episodes it took
    finished: str = ""  # "solved", "budget", or "" while it runs
    stopped: bool = False  # interrupted after this checkpoint, by Ctrl-C
    elapsed: float = 0.0
    log: list[dict[str, Any]] = field(default_factory=list)
    validated: list[dict[str, Any]] = field(default_factory=list)  # the stopping rule's verdicts


def can_resume(state: BaselineState) -> bool:
    """Whether a run stopped in this state can go on: its method keeps its state at each round's
    end, or it has not trained yet, or it has finished training (only its best's validation may
    be left). A PPO run killed mid-training, Ctrl-C or not, cannot: it would start untrained."""
    return state.method in RESUMABLE or state.episodes == 0 or bool(state.finished)


def save(path: Path, state: BaselineState) -> None:
    write_json(path, {"format": FORMAT, "version": VERSION, "simulator_model": MODEL_VERSION, **asdict(state)})


def is_baseline(data: Any) -> bool:
    return isinstance(data, dict) and data.get("format") == FORMAT


def load(path: Path, to_resume: bool = True) -> BaselineState:
    data = read_json(path, missing="no checkpoint here: not a run folder, or the run never started")
    return parse(data, path, to_resume)


def parse(data: Any, path: Path, to_resume: bool = True) -> BaselineState:
    """The baseline state in ``data``, read from ``path`` (named in errors), checked before it is trusted."""
    if not is_baseline(data):
        if isinstance(data, dict) and "checkpoint_version" in data:
            raise ConfigError(f"holds an evolution run, not a baseline: dogbot evolve --resume {path.parent}", source=path)
        raise ConfigError(f"expected a {FORMAT} checkpoint, got {describe(data)}", source=path)
    if data.get("version") != VERSION:
        raise ConfigError(f"unsupported version {data.get('version')!r}, expected {VERSION}", source=path, key="version")
    data = {k: v for k, v in data.items() if k not in ("format", "version")}
    check_simulator_model(data, path, to_resume)
    try:
        _Schema.model_validate(data)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path) from None
    _check_learner(path, data["method"], data["learner"])
    return BaselineState(**data)


def _check_learner(path: Path, method: str, learner: dict[str, Any] | None) -> None:
    """The learner's state is its method's (a resume restores it as is)."""
    if learner is None:
        return
    schema = LEARNERS.get(method)
    if schema is None:
        raise ConfigError(f"a {method} run keeps no learner state", source=path, key="learner")
    try:
        schema.model_validate(learner)
    except pydantic.ValidationError as error:
        raise config_error_from(error, path, "learner") from None


class _Solved(Entry):
    episodes: int = pydantic.Field(ge=0)  # the episodes the run took to find it


class _Words(Schema):
    state: int = pydantic.Field(ge=0, lt=2**128)
    inc: int = pydantic.Field(ge=0, lt=2**128)


class _PCG64(Schema):
    """numpy's PCG64 state, as ``bit_generator.state`` gives it."""

    bit_generator: Literal["PCG64"]
    state: _Words
    has_uint32: Literal[0, 1]
    uinteger: int = pydantic.Field(ge=0, lt=2**32)


class _RandomTables(Schema):
    rng: _PCG64


class _QLearning(_RandomTables):
    q: list[Annotated[list[float], pydantic.Field(min_length=4, max_length=4)]] = pydantic.Field(min_length=64,
                                                                                                  max_length=64)


LEARNERS: dict[str, type[Schema]] = {"random": _RandomTables, "qlearning": _QLearning}  # PPO keeps none


class _Schema(Schema):
    method: Literal["random", "qlearning", "ppo"]
    budget: int = pydantic.Field(ge=1)
    episodes: int = pydantic.Field(ge=0)
    round: int = pydantic.Field(ge=0)
    learner: dict[str, Any] | None
    best: Entry | None
    solved: _Solved | None
    finished: Literal["", "solved", "budget"]
    stopped: bool
    elapsed: float = pydantic.Field(ge=0)
    log: list[LogRow]
    validated: list[Verdict]

    @pydantic.model_validator(mode="after")
    def _consistent(self) -> "_Schema":
        # What the summary and the report read together must agree, or they fail later with a traceback.
        if (self.finished == "solved") != (self.solved is not None):
            raise ValueError(f"finished: {self.finished!r} with solved {'set' if self.solved else 'null'}")
        if self.round != len(self.log):
            raise ValueError(f"round: {self.round} with {len(self.log)} log rows (one per round run)")
        return self
