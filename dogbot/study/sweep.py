"""``dogbot sweep``: one run per config and seed, in parallel, restartable.

Layout: ``DIR/sweep.json`` and ``DIR/<config name>/seed-<N>/`` (a run folder
exactly as ``dogbot evolve --out`` writes it). Calling the same command again
skips finished runs and resumes the others from their checkpoints.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dogbot.config import check_maze_exists, load_config
from dogbot.errors import ConfigError, DogbotError
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.family import check_test_mazes
from dogbot.evolve.runfolder import RunFolder
from dogbot.resources import resolve_config
from dogbot.study.manifest import Manifest, merge_manifest, write_manifest
from dogbot.study.runs import RunSpec, missing_pictures
from dogbot.words import count


class SweepError(DogbotError):
    """Some runs of the sweep failed; the others are done and saved."""


@dataclass
class PlannedRun:
    spec: RunSpec
    generations: int  # the run's generation budget, for the progress bar
    state: RunState | None  # what its folder holds already, if anything

    @property
    def fraction(self) -> float:
        if self.state is None:
            return 0.0
        return min(1.0, self.state.generation / (self.generations + 1))

    @property
    def pending(self) -> bool:
        """Still something to do: not started, unfinished, or finished but missing its pictures."""
        if self.state is None or not self.state.finished:
            return True
        return missing_pictures(RunFolder(Path(self.spec.folder)), self.state)


@dataclass
class SweepPlan:
    out: Path
    manifest: Manifest
    runs: list[PlannedRun] = field(default_factory=list)


def plan_sweep(config_files: Sequence[str], seeds: Sequence[int], out: Path, overrides: dict[str, Any],
               flags: dict[str, Any] | None = None) -> SweepPlan:
    """Check every config and existing run folder before anything runs; one-line errors.
    ``overrides`` come from ``--set``, ``flags`` from options such as ``--generations``, which win;
    every run is given both (and sweep.json records both) as one set of overrides."""
    if "seed" in overrides:
        raise ConfigError("a sweep sets each run's seed; use --seeds", source="--set", key="seed")
    files: dict[str, str] = {}
    budgets: dict[str, int] = {}
    for file in map(str, map(resolve_config, config_files)):  # paths, or shipped configs' names
        config = load_config(file, overrides, flags)  # validates the overrides against each config too
        check_maze_exists(config, file)
        check_test_mazes(config, file, {**overrides, **(flags or {})})
        name = config.name  # one path component: checked by load_config
        if name in files:
            raise ConfigError(f"config name {name!r} is also {files[name]}'s; give one of them another name:",
                              source=file, key="name")
        files[name] = str(Path(file).resolve())
        budgets[name] = config.evolution.generations
    overrides = {**overrides, **(flags or {})}
    manifest = merge_manifest(out, Manifest(files, list(seeds), overrides))
    plan = SweepPlan(out, manifest)
    # Seed-major order: a sweep stopped half way has every config at the same seeds.
    for seed in seeds:
        for name, file in files.items():
            spec = RunSpec(name, file, seed, dict(overrides), str(out / name / f"seed-{seed}"))
            plan.runs.append(PlannedRun(spec, budgets[name], _existing_state(spec)))
    return plan


def _existing_state(spec: RunSpec) -> RunState | None:
    folder = RunFolder(Path(spec.folder))
    if not folder.checkpoint.exists():
        return None
    _check_same_config(spec, folder)
    return folder.load_state()


def _check_same_config(spec: RunSpec, folder: RunFolder) -> None:
    """A run folder made from another config (the file was edited since) must not be resumed."""
    expected = load_config(spec.config_file, {**spec.overrides, "seed": spec.seed})
    stored = folder.stored_config()
    shas = [hashlib.sha256(Path(m).read_bytes()).hexdigest() for m in expected.maze_files()]
    if stored.maze_hashes() != shas:
        raise ConfigError(f"the run was made with another maze than {expected.maze}", source=folder.config_file, key="maze")
    # Maze files are compared by their hashes above; a maze family has none, so its settings
    # are compared here (not the draw a stored config carries).
    skip = {"maze", "maze_sha256"} if expected.family is None else {"maze_sha256"}
    key = _first_difference(_without_draw(expected.to_dict()), _without_draw(stored.to_dict()), skip=skip)
    if key is not None:
        raise ConfigError(f"differs from {spec.config_file} with this sweep's settings; the config changed "
                          "since the run began (use another --out)", source=folder.config_file, key=key)


def _without_draw(config: dict[str, Any]) -> dict[str, Any]:
    maze = config.get("maze")
    if isinstance(maze, dict):
        return {**config, "maze": {k: v for k, v in maze.items() if k != "drawn"}}
    return config


def _first_difference(a: Any, b: Any, skip: set[str], prefix: str = "") -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in skip and not prefix:
                continue
            found = _first_difference(a.get(key), b.get(key), skip, f"{prefix}{key}.")
            if found is not None:
                return found
        return None
    return None if a == b else prefix.rstrip(".")


@dataclass
class SweepResult:
    runs: int = 0
    solved: int = 0
    computed: int = 0  # runs this invocation ran or resumed
    errors: list[str] = field(default_factory=list)

    def summary(self, out: Path) -> str:
        failed = len(self.errors)
        lines = [f"{count(self.runs, 'run')}: {self.solved} solved, {self.runs - self.solved - failed} not solved"
                 + (f", {failed} failed" if failed else "")
                 + f" ({self.computed} run now, {self.runs - self.computed - failed} already done)"]
        lines.append(f"sweep folder: {out}  (table: dogbot report {out})")
        return "\n".join(lines)


def start_manifest(plan: SweepPlan) -> None:
    """Written before the first run starts, so a killed sweep still says what it is."""
    write_manifest(plan.out, plan.manifest)
