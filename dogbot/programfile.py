"""best.json and hall_of_fame.json: evolved programs as documented, versioned JSON.

A program record (``best.json``, or one entry of ``hall_of_fame.json``)::

    format          "dogbot-program"
    schema_version  2 (1: before the validation block; still loads)
    dogbot_version  the version that wrote it
    simulator_model the simulator's MODEL_VERSION (trajectories change with it)
    typing          "strict" or "loose"
    program         the prefix token list, e.g. ["IF_NOT", "SL", "FORW", "LEFT"]
    text            the same program as readable if/then/else text
    fitness         mean fitness over the evaluation's trials
    seed, terms     the first trial's noise seed and its fitness terms
                    (isGoal, minDistance, hasObstacle, iskilled, Time) and
                    ``episode_fitness``: replaying with that seed gives exactly it
    trials          every trial: seed, fitness, terms
    generation      the generation it was evaluated in; run_seed the run's seed
    maze            name, sha256 and file (relative to the record's folder); for a
                    maze family: ``family`` (what it generates) and ``seeds``, the
                    mazes of the record's generation, which ``config.maze.drawn``
                    also holds, so replay and validation rebuild them
    config          the resolved experiment config (robot/gait, episode, fitness, gp)
    validation      how robust it is (dogbot.evolve.validation): trials, successes,
                    rate, interval (Wilson 95 %), seed and stream of the fresh
                    episodes, steps to the goal, shares ended dead / out of time,
                    per maze; min_rate and passed against evolution.validation.
                    Written when the run ends; absent in a run still going.

A hall of fame is ``{"format": "dogbot-hall-of-fame", "schema_version": 2,
"entries": [record, ...]}``, best first; ``FILE#N`` names entry N (from 0),
and a run folder stands for its best.json.

Loading never evaluates anything: tokens are parsed against the primitive set.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import pydantic
from deap import gp

from dogbot import __version__
from dogbot.config import ExperimentConfig
from dogbot.errors import ConfigError
from dogbot.gp.primitives import TYPINGS, make_pset
from dogbot.gp.text import to_text
from dogbot.gp.tokens import from_tokens, split_program_text
from dogbot.maze.loader import load_maze
from dogbot.resources import resolve_maze, resolve_program, shipped_programs
from dogbot.sim.simulator import MODEL_VERSION
from dogbot.validation import MISSING, config_error_from, describe, read_bytes, read_json, read_yaml

SCHEMA_VERSION = 2
READABLE_VERSIONS = (1, 2)  # 1 has no validation block; nothing else changed
PROGRAM_FORMAT = "dogbot-program"
HALL_FORMAT = "dogbot-hall-of-fame"


def program_record(
    *,
    tokens: list[str],
    text: str,
    typing: str,
    evaluation: dict[str, Any],
    generation: int,
    config: ExperimentConfig,
    maze_name: str,
    maze_sha256: str,
    maze_file: str,
) -> dict[str, Any]:
    trials = evaluation["trials"]
    first = trials[0]
    return {
        "format": PROGRAM_FORMAT,
        "schema_version": SCHEMA_VERSION,
        "dogbot_version": __version__,
        "simulator_model": MODEL_VERSION,
        "typing": typing,
        "program": list(tokens),
        "text": text,
        "fitness": evaluation["fitness"],
        "seed": first["seed"],
        "episode_fitness": first["fitness"],
        "terms": first["terms"],
        "trials": trials,
        "generation": generation,
        "run_seed": config.seed,
        "maze": {"name": maze_name, "sha256": maze_sha256, "file": maze_file},
        "config": config.to_dict(),
    }


def hall_record(entries: list[dict[str, Any]]) -> dict[str, Any]:
    return {"format": HALL_FORMAT, "schema_version": SCHEMA_VERSION, "entries": entries}


@dataclass(frozen=True)
class LoadedProgram:
    record: dict[str, Any]
    tree: gp.PrimitiveTree
    config: ExperimentConfig  # with the maze path resolved next to the record
    source: str
    note: str | None = None  # one line for the user, e.g. about an older record
    entry: int | None = None  # the N of a ``FILE#N`` source (split_spec read it)

    @property
    def file(self) -> str:
        """The record's file: ``source`` without its ``#N`` (a "#" in the file's own name stays)."""
        return self.source if self.entry is None else self.source.removesuffix(f"#{self.entry}")

    def maze_config(self, mazes: Sequence[str | Path] = ()) -> ExperimentConfig:
        """The config to run the program with: in ``mazes`` (files or shipped names), or in the
        maze(s) beside the record, which must be the one the program was evolved on."""
        if mazes:
            files = [str(resolve_maze(m)) for m in mazes]
            # Other mazes: the record's sha256 belongs to its own.
            return self.config.model_copy(update={"maze": files[0] if len(files) == 1 else files, "maze_sha256": None})
        if self.config.family is not None:
            return self.config  # a family's record carries its draw: no maze file beside it to check
        own = self.record.get("maze")
        name = own.get("name") if isinstance(own, dict) else None
        path = Path(self.config.maze_files()[0])
        if not path.is_file():
            what = f"the program was evolved on {name}: put its maze file there" if name else "put its maze file there"
            raise ConfigError(f"{path}: no such maze file; {what}, or give --maze", source=self.file, key="config.maze")
        if name and own.get("sha256") != hashlib.sha256(read_bytes(path)).hexdigest():
            here = load_maze(path).name
            if here != name:  # the same maze edited is the sha check's "has changed" (Experiment.from_config)
                raise ConfigError(f"{path} is {here}, but the program was evolved on {name}: put {name}'s maze file "
                                  "there, or give --maze", source=self.file, key="maze.name")
        return self.config


def old_record_note(source: str, record: dict[str, Any]) -> str | None:
    """The note for a record written before validation blocks, else None."""
    if record.get("schema_version") == 1:
        return f"note: {source}: schema version 1, written before validation; run dogbot validate to measure its robustness"
    return None


BEST = "best.json"  # the program a run folder stands for


def split_spec(spec: str | Path) -> tuple[Path, int | None]:
    """``FILE``, ``FILE#N`` or a run folder (its best.json): the file, and the entry number if one is given."""
    text = str(spec)
    name, index = text, None
    if "#" in text and not Path(text).exists():  # a file or folder whose own name holds a "#" is itself
        name, _, number = text.rpartition("#")
        if not re.fullmatch(r"[0-9]+", number):  # ASCII digits only: str.isdigit also takes "²" and "١"
            raise ConfigError(f"entry number must be a non-negative integer, got {number!r}", source=name)
        index = int(number)
    path = Path(name)
    if path.is_dir():
        path = path / BEST
        if not path.is_file():
            raise ConfigError(f"a folder without {BEST}: not a run folder, or its run has not finished generation 0",
                              source=name)
    return path, index


def _read_records(path: Path, missing: str = MISSING) -> list[tuple[str, dict[str, Any]]]:
    """The program records of a best.json or hall_of_fame.json; a YAML file is named for what it is."""
    if path.suffix.lower() in (".yaml", ".yml"):
        data, _ = read_yaml(path)
        if isinstance(data, dict) and "maze" in data:
            raise ConfigError(f"a config, not a program: evolve one with dogbot evolve {path}, then give its run folder "
                              f"or {BEST}", source=path)
        what = "a maze, not a program (give it with --maze)" if isinstance(data, dict) and "start" in data else \
            "YAML, not a program"
        raise ConfigError(f"{what}; a program is a {BEST}, hall_of_fame.json#N or a run folder", source=path)
    return _records(path, read_json(path, missing=missing))


def _records(path: Path, data: Any) -> list[tuple[str, dict[str, Any]]]:
    """The program records in a file, each with its key path prefix."""
    if not isinstance(data, dict):
        raise ConfigError("expected a JSON object", source=path)
    fmt = data.get("format")
    if fmt == PROGRAM_FORMAT:
        return [("", data)]
    if fmt == HALL_FORMAT:
        _check_version(path, data, "")
        entries = data.get("entries")
        if not isinstance(entries, list) or not entries:
            raise ConfigError("expected a non-empty list of programs", source=path, key="entries")
        for i, entry in enumerate(entries):
            if not isinstance(entry, dict):
                raise ConfigError(f"expected a program record (a mapping), got {describe(entry)}", source=path,
                                  key=f"entries[{i}]")
        return [(f"entries[{i}].", entry) for i, entry in enumerate(entries)]
    raise ConfigError(f"expected {PROGRAM_FORMAT!r} or {HALL_FORMAT!r}, got {fmt!r}", source=path, key="format")


class ReadBack(pydantic.BaseModel):
    """A part of a record dogbot wrote, checked as far as it is read back; the rest is kept as written."""

    model_config = pydantic.ConfigDict(extra="allow", strict=True, allow_inf_nan=False)


class ValidationBlock(ReadBack):
    """A record's validation (or held-out) block: the figures the summaries and the report print."""

    trials: int = pydantic.Field(ge=1)
    successes: int = pydantic.Field(ge=0)
    rate: float = pydantic.Field(ge=0, le=1)
    interval: Annotated[tuple[float, float], pydantic.Strict(False)]  # a JSON list


def _check_blocks(path: Path, record: dict[str, Any], prefix: str) -> None:
    for key in ("validation", "held_out"):
        if record.get(key) is None:
            continue
        try:
            ValidationBlock.model_validate(record[key])
        except pydantic.ValidationError as error:
            raise config_error_from(error, path, f"{prefix}{key}") from None


def _check_version(path: Path, record: dict[str, Any], prefix: str) -> None:
    version = record.get("schema_version")
    if version not in READABLE_VERSIONS:
        raise ConfigError(f"unsupported version {version!r}, expected {SCHEMA_VERSION}", source=path, key=f"{prefix}schema_version")


def _parse_record(path: Path, prefix: str, record: dict[str, Any], typing: str | None) -> tuple[gp.PrimitiveTree, ExperimentConfig]:
    _check_version(path, record, prefix)
    if record.get("format", PROGRAM_FORMAT) != PROGRAM_FORMAT:
        raise ConfigError(f"expected {PROGRAM_FORMAT!r}", source=path, key=f"{prefix}format")
    try:
        config = ExperimentConfig.model_validate(record.get("config"))
    except pydantic.ValidationError as error:
        raise config_error_from(error, path, f"{prefix}config") from None
    record_typing = record.get("typing")
    if record_typing not in TYPINGS:
        raise ConfigError(f"expected one of {', '.join(TYPINGS)}, got {record_typing!r}", source=path, key=f"{prefix}typing")
    wanted = typing or record_typing
    if typing == "strict" and record_typing != "strict":
        raise ConfigError(f"a {record_typing} program cannot run with strict typing", source=path, key=f"{prefix}typing")
    tree = from_tokens(record.get("program"), make_pset(wanted), config.gp.max_depth, path, key=f"{prefix}program")
    _check_blocks(path, record, prefix)
    mazes = [m if Path(m).is_absolute() else str(path.parent / m) for m in config.maze_files()]
    return tree, config.with_mazes(mazes)


def _entry(path: Path, records: list[tuple[str, dict[str, Any]]], index: int) -> tuple[str, dict[str, Any]]:
    """Entry ``index`` of a file's records (``FILE#N``), or a one-line error."""
    if index and records[0][0] == "":
        raise ConfigError(f"a best.json holds one program (#0, or no #); #{index} picks an entry of a hall_of_fame.json",
                          source=path)
    if index >= len(records):
        raise ConfigError(f"entry {index} does not exist: the file has {len(records)}, numbered from 0 "
                          f"(#0 to #{len(records) - 1})", source=path)
    return records[index]


def load_program(spec: str | Path) -> LoadedProgram:
    """Load ``best.json``, a hall of fame (its best entry), ``hall_of_fame.json#N``, a run folder's
    best.json, or a shipped reference program by name (``maze1-wall-follower``)."""
    path, index = split_spec(spec)
    path = resolve_program(path)
    records = _read_records(path, missing=f"no such file, and no shipped program of that name "
                                          f"(shipped: {', '.join(shipped_programs())})")
    prefix, record = _entry(path, records, index or 0)
    tree, config = _parse_record(path, prefix, record, None)
    source = str(path) + (f"#{index}" if index is not None else "")  # a run folder: its best.json
    return LoadedProgram(record, tree, config, source, old_record_note(source, record), index)


def program_from_text(text: str, config: ExperimentConfig, source: str = "--program") -> LoadedProgram:
    """A hand-written program, ``"IF_NOT SL FORW LEFT"``, to run under ``config``: its
    tokens are parsed for the config's ``gp.typing`` as a file's are, never evaluated."""
    tokens = split_program_text(text)
    typing = config.gp.typing
    tree = from_tokens(tokens, make_pset(typing), config.gp.max_depth, source, key="token")
    record = {"format": PROGRAM_FORMAT, "typing": typing, "program": tokens, "text": to_text(tree)}
    return LoadedProgram(record, tree, config, source)


def load_seed_programs(spec: str | Path, typing: str, max_depth: int) -> list[gp.PrimitiveTree]:
    """Every program of a best.json or hall of fame, parsed for ``typing`` (staged evolution)."""
    path, index = split_spec(spec)
    records = _read_records(path)
    if index is not None:
        records = [_entry(path, records, index)]
    trees = []
    for prefix, record in records:
        _check_version(path, record, prefix)
        record_typing = record.get("typing")
        if typing == "strict" and record_typing != "strict":
            raise ConfigError(f"a {record_typing} program cannot seed a strict run", source=path, key=f"{prefix}typing")
        trees.append(from_tokens(record.get("program"), make_pset(typing), max_depth, path, key=f"{prefix}program"))
    return trees
