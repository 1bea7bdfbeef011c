"""The run folder: everything a run leaves for replay, resume, plots and comparison.

    config.yaml         the resolved config, every default filled in, with the maze's sha256
    maze.yaml           a copy of the maze, so the folder replays on its own
                        (maze-1.yaml, maze-2.yaml, ... for a multi-maze run)
    log.csv             one row per generation (reached_goal: the candidates, programs
                        that reached the goal in all their trials)
    best.json           the best program (dogbot.programfile format), with its validation
    hall_of_fame.json   the 10 best distinct programs, each with its validation
    checkpoint.json     the state to resume from, written atomically every generation
    fitness.png         best / mean / median fitness by generation
    best-path.png       the best program's episode in the maze
    fitness.txt         only for a custom fitness (the Python API's ``fitness=``): its name,
                        so that a resume without that function is refused, not silently
                        continued with the paper's
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from dogbot.atomic import make_dir, write_bytes, write_json, write_text
from dogbot.config import ExperimentConfig, parse_config
from dogbot.errors import ConfigError
from dogbot.evolve import checkpoint
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.logrow import csv_columns
from dogbot.maze.model import Maze
from dogbot.programfile import hall_record, program_record
from dogbot.validation import read_text, read_yaml

MAZE_COPY = "maze.yaml"
FITNESS_NAME = "fitness.txt"


@dataclass(frozen=True)
class RunFolder:
    path: Path

    @property
    def checkpoint(self) -> Path:
        return self.path / "checkpoint.json"

    @property
    def config_file(self) -> Path:
        return self.path / "config.yaml"

    def create(self, config: ExperimentConfig, mazes: Sequence[Maze], command: str = "dogbot evolve") -> ExperimentConfig:
        """Lay out a new folder for a run of ``command``; returns the config as stored (maze paths: the copies)."""
        self.check_new()
        make_dir(self.path)
        copies = maze_copies(config)
        for copy, maze in zip(copies, mazes):
            write_bytes(self.path / copy, Path(maze.source).read_bytes())
        stored = config.with_mazes(copies, [m.sha256 for m in mazes])
        self.write_config(stored, command)
        return stored

    def write_fitness_name(self, name: str) -> None:
        """Record that the run scores episodes with the custom fitness ``name`` (module.qualname)."""
        write_text(self.path / FITNESS_NAME, name + "\n")

    def fitness_name(self) -> str | None:
        """The custom fitness the run was started with, or None for the config's (the paper's)."""
        path = self.path / FITNESS_NAME
        return read_text(path).strip() if path.exists() else None

    def check_new(self) -> None:
        """Refuse a folder that holds a run already (before anything is written into it)."""
        if self.checkpoint.exists():
            raise ConfigError("already holds a run; use --resume to continue it", source=self.path)

    def discard(self) -> None:
        """Undo ``create`` for a run that failed to start: remove the files a new run
        writes, then the folder if nothing else is in it (never anything else)."""
        for name in (MAZE_COPY, "config.yaml", FITNESS_NAME, "checkpoint.json", "log.csv", "best.json", "hall_of_fame.json"):
            (self.path / name).unlink(missing_ok=True)
        try:
            self.path.rmdir()
        except OSError:
            pass  # not empty (the user's own files), or already gone

    def write_config(self, config: ExperimentConfig, command: str = "dogbot evolve") -> None:
        """config.yaml: the run's resolved config (its mazes: the copies beside it), headed by
        the ``command`` that made the run."""
        stored = config.with_mazes(maze_copies(config))
        where = ("the mazes are generated from maze: (a family)" if config.family is not None
                 else "the maze is the copy beside this file")
        header = f"# Resolved by {command}: every default filled in; {where}.\n"
        write_text(self.config_file, header + yaml.safe_dump(stored.to_dict(), sort_keys=False))

    def save(self, state: RunState, config: ExperimentConfig, maze: Maze) -> None:
        """Write the checkpoint first: everything else can be rebuilt from it."""
        checkpoint.save(self.checkpoint, state)
        self.write_log(state.log)
        if state.best is not None:
            write_json(self.path / "best.json", self.record(state.best, config, maze))
        if state.hall_of_fame:
            write_json(self.path / "hall_of_fame.json", hall_record([self.record(e, config, maze) for e in state.hall_of_fame]))

    def record(self, entry: dict[str, Any], config: ExperimentConfig, maze: Maze) -> dict[str, Any]:
        if config.family is not None:
            return self._family_record(entry, config)
        record = program_record(
            tokens=entry["program"],
            text=entry["text"],
            typing=config.gp.typing,
            evaluation=entry["evaluation"],
            generation=entry["generation"],
            # The record travels with the folder: its maze is the copy beside it.
            config=config.with_mazes(maze_copies(config)),
            maze_name=maze.name,
            maze_sha256=maze.sha256,
            maze_file=maze_copies(config)[0],
        )
        return _with_checks(record, entry)

    def _family_record(self, entry: dict[str, Any], config: ExperimentConfig) -> dict[str, Any]:
        """A maze family's record: its config stands for the mazes of the entry's generation
        (maze.drawn), so that replay and validation rebuild them from the record alone."""
        assert config.family is not None
        drawn = config.with_drawn(entry["mazes"])
        record = program_record(
            tokens=entry["program"], text=entry["text"], typing=config.gp.typing, evaluation=entry["evaluation"],
            generation=entry["generation"], config=drawn, maze_name="", maze_sha256="", maze_file="",
        )
        record["maze"] = {"family": config.family.describe(), "seeds": list(entry["mazes"])}
        return _with_checks(record, entry)

    def write_log(self, log: list[dict[str, Any]]) -> None:
        buffer = io.StringIO()
        columns = csv_columns(log)
        writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in log:
            writer.writerow({k: _fmt(row[k]) for k in columns})
        write_text(self.path / "log.csv", buffer.getvalue())

    def load_state(self) -> RunState:
        return checkpoint.load(self.checkpoint)

    def stored_config(self) -> ExperimentConfig:
        """config.yaml as written (maze paths as stored, relative to the folder), validated:
        a damaged or hand-edited file is one line with its key path."""
        return parse_config(read_yaml(self.config_file)[0], self.config_file)


def _with_checks(record: dict[str, Any], entry: dict[str, Any]) -> dict[str, Any]:
    """The entry's confirmation and validation blocks, when it has them."""
    for block in ("confirmation", "validation"):
        if block in entry:
            record[block] = entry[block]
    return record


def maze_copies(config: ExperimentConfig) -> list[str]:
    """The names of the maze copies in a run folder: maze.yaml, or maze-1.yaml ... for several."""
    files = config.maze_files()
    if isinstance(config.maze, str):
        return [MAZE_COPY]
    return [f"maze-{i + 1}.yaml" for i in range(len(files))]


def _fmt(value: Any) -> Any:
    return f"{value:.6g}" if isinstance(value, float) else value
