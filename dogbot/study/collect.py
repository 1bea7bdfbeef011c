"""Find run folders under the report's directories and read what the report needs.

Only JSON, CSV and YAML (safe_load) are read; nothing is unpickled or executed.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dogbot.baseline import state as baseline_state
from dogbot.baseline.run import nominal_budget
from dogbot.config import ExperimentConfig
from dogbot.errors import ConfigError
from dogbot.evolve import checkpoint, held_out
from dogbot.evolve.runfolder import RunFolder
from dogbot.validation import read_json


@dataclass(frozen=True)
class RunRecord:
    folder: Path
    config: ExperimentConfig  # the run's resolved config.yaml
    finished: str  # "solved", "generations", or "" for a run still going (or stopped)
    solved_generation: int | None  # None also for a run that stopped before validation existed
    log: list[dict[str, Any]]  # the checkpoint's log (LogRow fields), one row per generation evaluated
    validation: dict[str, Any] | None = None  # the best program's validation block, if it has one
    method: str = "gp"  # or a baseline's: random, qlearning, ppo (its rounds are the "generations")
    budget: int | None = None  # a baseline's episode budget
    held_out: dict[str, Any] | None = None  # best.json's held-out block (dogbot validate --record), if any
    simulator_model: int | None = None  # the model the run was made with; None: not recorded (before 8aca514)

    @property
    def name(self) -> str:
        name = self.config.name or self.folder.name
        return name if self.method == "gp" else f"{name} {self.method}"

    @property
    def episode_budget(self) -> int:
        """The episodes the run could spend: a baseline's budget; evolution's nominal one."""
        return self.budget if self.budget is not None else nominal_budget(self.config)

    @property
    def episodes(self) -> int:
        """Episodes the run spent in all (its log's evaluations)."""
        return self.episodes_until(int(self.log[-1]["generation"])) if self.log else 0

    @property
    def solved_episodes(self) -> int | None:
        """Episodes run up to and including the round or generation that solved it."""
        return None if self.solved_generation is None else self.episodes_until(self.solved_generation)

    @property
    def seed(self) -> int:
        return self.config.seed

    @property
    def generations(self) -> int:
        return self.config.evolution.generations

    @property
    def population(self) -> int:
        return self.config.gp.population

    @property
    def offspring(self) -> int:
        return self.config.gp.offspring

    def episodes_until(self, generation: int) -> int:
        """Episodes run in generations 0..generation (cache hits cost none)."""
        return int(sum(row["evaluations"] for row in self.log if row["generation"] <= generation))

    @property
    def final_best(self) -> float:
        """The best fitness the run found (the log's best column, over all its generations)."""
        return max(row["best"] for row in self.log)


def find_run_folders(directories: Sequence[str | Path]) -> list[Path]:
    """Folders (at any depth, the given ones included) that hold checkpoint.json, each once however
    it is reached (a directory given twice, by another path or through a link). One without its
    config.yaml is found too, for the report to name as unreadable rather than leave out unsaid."""
    found: dict[Path, Path] = {}
    for directory in map(Path, directories):
        if not directory.is_dir():
            raise ConfigError("not a directory", source=directory)
        for marker in sorted(directory.rglob("checkpoint.json")):
            found.setdefault(marker.parent.resolve(), marker.parent)
    return sorted(found.values())


def read_run(folder: Path) -> RunRecord:
    path = folder / "checkpoint.json"
    data = read_json(path)  # read once: checkpoints are large, and a report reads many
    model = data.get("simulator_model") if isinstance(data, dict) else None
    # A report reads a finished run's figures under any simulator model (a run folder keeps the
    # model it was made with); only going on with a run needs today's.
    if baseline_state.is_baseline(data):
        return _read_baseline(folder, baseline_state.parse(data, path, to_resume=False), model)
    state = checkpoint.parse(data, path, to_resume=False)
    config = RunFolder(folder).stored_config()
    # Solved means its best candidate passed validation: a run from before validation
    # stopped on a program that merely reached the goal, and does not count.
    solved_entry = state.solved if state.finished == "solved" else None
    solved = solved_entry["generation"] if solved_entry and solved_entry.get("validation") is not None else None
    validation = state.best.get("validation") if state.best else None
    return RunRecord(folder, config, state.finished, solved, state.log, validation, held_out=held_out.read(folder),
                     simulator_model=model)


def _read_baseline(folder: Path, state: baseline_state.BaselineState, model: int | None) -> RunRecord:
    config = RunFolder(folder).stored_config()
    solved = state.solved["generation"] if state.finished == "solved" and state.solved else None
    validation = state.best.get("validation") if state.best else None
    return RunRecord(folder, config, state.finished, solved, state.log, validation, state.method, state.budget,
                     held_out.read(folder), model)


def fingerprint(record: RunRecord) -> str:
    """What makes runs comparable: the resolved config without its seed, its maze path and
    its evaluation section (backend and workers do not change results). The maze's sha256
    stays in: another maze is another group; so does a maze family, which has no files."""
    dropped = ("seed", "evaluation") if record.config.family is not None else ("seed", "maze", "evaluation")
    rest = {k: v for k, v in record.config.to_dict().items() if k not in dropped}
    rest["method"] = record.method
    if record.method != "gp":
        rest["budget"] = record.budget
    return json.dumps(rest, sort_keys=True, default=str)
