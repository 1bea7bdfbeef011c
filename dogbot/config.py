"""The experiment config: one schema for every section, validated with key paths.

Every number of the paper is a default here, so a config file only states
what it changes. Depths count levels: a lone terminal is 1 level deep, ``IF_NOT(SL, FORW,
BACK)`` is 2, and the paper's "four layers" is ``init_depth: [2, 4]``.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import Discriminator, Field, Tag, ValidationError, field_validator, model_validator

from dogbot.episode.fitness import FitnessWeights
from dogbot.episode.runner import EpisodeLimits
from dogbot.errors import ConfigError, UsageError
from dogbot.gp.variation import check_probabilities
from dogbot.limits import (
    MAX_GENERATIONS,
    MAX_MAZES,
    MAX_POPULATION,
    MAX_STEPS,
    MAX_TRIALS,
    MAX_WORKERS,
)
from dogbot.maze.family import MazeFamily
from dogbot.resources import resolve_maze
from dogbot.sim.gait import DRIVE_FORCE, DRIVE_TORQUE, MAX_SUBSTEP_TRAVEL, SHIPPED_GAIT, GaitModel, Motion, cycle_travel, least_drive
from dogbot.twin.settings import TwinSettings
from dogbot.vocabulary import ACTIONS
from dogbot.validation import SHA256_PATTERN, Schema, config_error_from, describe, read_yaml, unreadable_value


class MotionConfig(Schema):
    # allow_inf_nan=False: a NaN would pass every bound below (each comparison is False).
    step: float = Field(allow_inf_nan=False)
    turn: float = Field(allow_inf_nan=False)
    step_sd: float = Field(0.0, ge=0, allow_inf_nan=False)
    turn_sd: float = Field(0.0, ge=0, allow_inf_nan=False)
    build_step_sd: float = Field(0.0, ge=0, allow_inf_nan=False)
    """The spread of the mean step from robot to robot; each episode draws its robot's."""
    build_turn_sd: float = Field(0.0, ge=0, allow_inf_nan=False)
    """The spread of the mean turn from robot to robot (a calibrated robot is one robot: 0)."""
    max_force: float = Field(DRIVE_FORCE, gt=0, allow_inf_nan=False)
    """How hard the legs push the body against an obstacle (kg cm/s^2): the drive's force limit."""
    max_torque: float = Field(DRIVE_TORQUE, gt=0, allow_inf_nan=False)
    """How hard they twist it (kg cm^2/s^2): the drive's torque limit."""


def _shipped_motion(action: str) -> MotionConfig:
    m = SHIPPED_GAIT.motions[action]
    return MotionConfig(**dataclasses.asdict(m))


class GaitConfig(Schema):
    FORW: MotionConfig = _shipped_motion("FORW")
    BACK: MotionConfig = _shipped_motion("BACK")
    LEFT: MotionConfig = _shipped_motion("LEFT")
    RIGHT: MotionConfig = _shipped_motion("RIGHT")


class RandomizeConfig(Schema):
    """Per-episode gait means (Jakobi's "envelope of noise"): every episode scales each
    behaviour's mean step length by (1 + u) and its mean turn by (1 + v), u and v drawn
    uniformly from [-step, step] and [-turn, turn] with the episode's seed. A program
    evolved so must work for any robot in that envelope, not just the calibrated one."""

    step: float = Field(0.0, ge=0, lt=1)
    turn: float = Field(0.0, ge=0, lt=1)


MAX_SUBSTEPS = 200
"""robot.substeps: physics steps per gait cycle."""


class RobotConfig(Schema):
    gait: GaitConfig = GaitConfig()
    distribution: Literal["normal", "uniform"] = "normal"
    substeps: int = Field(8, ge=1, le=MAX_SUBSTEPS)
    cycle_seconds: float = Field(0.8, gt=0)
    randomize: RandomizeConfig | None = None

    @model_validator(mode="after")
    def _no_step_through_walls(self) -> "RobotConfig":
        envelope = self.randomize or RandomizeConfig()
        for name in ACTIONS:
            travel = cycle_travel(getattr(self.gait, name), self.distribution, 1 + envelope.step, 1 + envelope.turn)
            if travel <= MAX_SUBSTEP_TRAVEL * self.substeps:
                continue
            need = math.ceil(travel / MAX_SUBSTEP_TRAVEL)
            cure = f"raise substeps to {need} or shorten the gait" if need <= MAX_SUBSTEPS else "shorten the gait"
            raise ValueError(
                f"gait.{name}: a cycle can move the robot up to {travel:.3g} cm, "
                f"{travel / self.substeps:.3g} cm a substep (substeps: {self.substeps}); above "
                f"{MAX_SUBSTEP_TRAVEL:g} cm a substep the contact solver lets the robot through walls: {cure}"
            )
        return self

    @model_validator(mode="after")
    def _drive_keeps_up(self) -> "RobotConfig":
        envelope = self.randomize or RandomizeConfig()
        for name in ACTIONS:
            motion = getattr(self.gait, name)
            force, torque = least_drive(motion, self.distribution, self.cycle_seconds, self.substeps,
                                        1 + envelope.step, 1 + envelope.turn)
            for key, have, need in (("max_force", motion.max_force, force), ("max_torque", motion.max_torque, torque)):
                if have < need:
                    raise ValueError(f"gait.{name}.{key}: {have:g} cannot bring the robot to the cycle's speed within "
                                     f"a substep; at least {need:.3g} (fewer substeps need less)")
        return self

    def gait_model(self) -> GaitModel:
        motions = {
            name: Motion(**m.model_dump())
            for name, m in (("FORW", self.gait.FORW), ("BACK", self.gait.BACK), ("LEFT", self.gait.LEFT), ("RIGHT", self.gait.RIGHT))
        }
        return GaitModel(motions, self.distribution)


class EpisodeConfig(Schema):
    """``steps_per_metre``: when set, the step limit of an episode scales with its maze:
    ceil(steps_per_metre x the maze's shortest path in metres), at most ``max_steps``
    (dogbot.experiment.step_limit)."""

    max_steps: int = Field(100, ge=1, le=MAX_STEPS)
    dead_repeats: int = Field(50, ge=1, le=MAX_STEPS)
    steps_per_metre: float | None = Field(None, gt=0)

    def limits(self) -> EpisodeLimits:
        return EpisodeLimits(self.max_steps, self.dead_repeats)


_PAPER_WEIGHTS = FitnessWeights()


class FitnessConfig(Schema):
    """The paper's weights (defined once, in dogbot.episode.fitness) and the distance metric."""

    base: float = _PAPER_WEIGHTS.base
    goal: float = _PAPER_WEIGHTS.goal
    distance: float = _PAPER_WEIGHTS.distance
    obstacle: float = _PAPER_WEIGHTS.obstacle
    killed: float = _PAPER_WEIGHTS.killed
    time: float = _PAPER_WEIGHTS.time
    distance_metric: Literal["euclidean", "geodesic"] = "euclidean"

    def weights(self) -> FitnessWeights:
        return FitnessWeights(**self.model_dump(exclude={"distance_metric"}))


class Probabilities(Schema):
    reproduction: float = Field(0.1, ge=0, le=1)
    crossover: float = Field(0.6, ge=0, le=1)
    mutation: float = Field(0.2, ge=0, le=1)
    permutation: float = Field(0.1, ge=0, le=1)

    @model_validator(mode="after")
    def _sum_to_one(self) -> "Probabilities":
        check_probabilities(self.model_dump())  # breeding's own rule
        return self


DepthRange = Annotated[list[int], Field(min_length=2, max_length=2)]  # [min, max]


class GPConfig(Schema):
    typing: Literal["strict", "loose"] = "strict"
    population: int = Field(100, ge=1, le=MAX_POPULATION)
    parents: int = Field(100, ge=1, le=MAX_POPULATION)
    offspring: int = Field(500, ge=1, le=MAX_POPULATION)
    elite: int = Field(10, ge=1)
    probabilities: Probabilities = Probabilities()
    init_depth: DepthRange = [2, 4]
    mutation_depth: DepthRange = [1, 3]
    max_depth: int = Field(8, ge=1, le=18)

    @model_validator(mode="after")
    def _consistent(self) -> "GPConfig":
        for key in ("init_depth", "mutation_depth"):
            low, high = getattr(self, key)
            if not 1 <= low <= high:
                raise ValueError(f"{key}: needs 1 <= min <= max, got [{low}, {high}]")
        if self.init_depth[1] > self.max_depth:
            raise ValueError(f"init_depth: max {self.init_depth[1]} exceeds max_depth {self.max_depth}")
        if self.elite > self.parents:
            raise ValueError(f"elite: {self.elite} exceeds parents {self.parents}")
        return self


class ValidationConfig(Schema):
    """What makes a program robust: it reaches the goal in at least ``min_rate``
    of ``trials`` fresh episodes per maze (dogbot.evolve.validation)."""

    trials: int = Field(100, ge=1, le=MAX_TRIALS)
    min_rate: float = Field(0.9, ge=0, le=1)
    # A maze family only: validation runs in the first ``mazes`` test mazes the family
    # keeps, and passes when the program passes (min_rate) in at least ``min_mazes`` of them.
    mazes: int = Field(20, ge=1, le=MAX_MAZES)
    min_mazes: float = Field(0.9, ge=0, le=1)
    body: Literal["sim", "twin"] = "sim"
    """Where candidates are validated: the simulator, or the MuJoCo twin (the ``twin``
    extra), so that a run counts as solved only when the physical model walks its winner."""


class EvolutionConfig(Schema):
    """``trials`` noisy episodes per program (per maze); a program that reaches the goal
    in one of them gets ``goal_trials`` in all, so that robust programs can be told from
    lucky ones where it matters. With ``race``, those extra trials stop for a program
    as soon as it can no longer enter the kept parents (dogbot.evolve.racing). With
    ``memory``, a behaviour that stays in the population keeps its earlier trials, and
    is ranked on all of them (dogbot.evolve.memory)."""

    generations: int = Field(50, ge=0, le=MAX_GENERATIONS)
    trials: int = Field(1, ge=1, le=MAX_TRIALS)
    goal_trials: int | None = Field(None, ge=1, le=MAX_TRIALS)  # default: trials
    race: bool = False
    # Rank each behaviour on its trials pooled over the generations it has been in the
    # population, not this generation's alone (dogbot.evolve.memory).
    memory: bool = False
    stop_on_success: bool = True
    confirm_trials: int = Field(0, ge=0, le=MAX_TRIALS)
    validation: ValidationConfig = ValidationConfig()
    # An unsolved run's best: the paper's, ranked in training, or the record (the best
    # or a hall-of-fame entry) that did best in validation (dogbot.evolve.robustness).
    best_by: Literal["training", "validation"] = "training"
    # With best_by: validation, also this many of the candidates the stopping rule screened
    # and turned away, those that survived the most validation episodes: validated in full
    # at the end and ranked with the hall of fame (dogbot.evolve.robustness.finalists).
    finalists: int = Field(0, ge=0, le=100)

    @model_validator(mode="after")
    def _goal_trials_at_least_trials(self) -> "EvolutionConfig":
        if self.goal_trials is not None and self.goal_trials < self.trials:
            raise ValueError(f"goal_trials: {self.goal_trials} is fewer than trials ({self.trials})")
        if self.finalists and self.best_by != "validation":
            raise ValueError(f"finalists: {self.finalists} takes best_by: validation, which ranks them (or set "
                             "finalists: 0)")
        if self.finalists and not self.stop_on_success:
            # Without the stopping rule nothing is screened, so there would be no finalists.
            raise ValueError(f"finalists: {self.finalists} takes stop_on_success: true, whose screening they "
                             "are chosen from (or set finalists: 0)")
        return self

    @property
    def most_trials(self) -> int:
        return self.goal_trials or self.trials


class InitConfig(Schema):
    seed_from: list[str] = []


class EvaluationConfig(Schema):
    backend: Literal["local", "dask"] = "local"
    address: str | None = None  # the Dask scheduler, e.g. tcp://10.0.0.5:8786
    workers: int | None = Field(None, ge=1, le=MAX_WORKERS)
    cache: bool = True  # a new run refuses false (dogbot.evolve.run); older run folders with it still load

    @model_validator(mode="after")
    def _address_for_dask(self) -> "EvaluationConfig":
        if self.backend == "dask" and not self.address:
            raise ValueError("address: the dask backend needs a scheduler address (or --scheduler)")
        return self


class SelectionConfig(Schema):
    """How the kept parents are chosen.

    ``truncation`` (the paper): the ``parents`` best, by mean fitness over the
    trials (``rank: fitness``) or by success rate first and mean fitness among
    equals (``rank: success``). ``lexicase``: DEAP's automatic epsilon-lexicase
    selection over the per-trial fitnesses (every trial a case), which favours
    programs that do well on every episode over ones with a good mean; the ``elite``
    best by ``rank`` are kept as well. ``novelty``: novelty search (Lehman & Stanley 2011).
    ``random``: random search, the yardstick for all of them: every generation is
    ``gp.offspring`` fresh random programs (``gp.init_depth``), evaluated as GP's
    offspring are, and the run keeps the best it has seen.

    Novelty: behaviour = the robot's final position; novelty = mean distance to
    the ``k`` nearest behaviours among the current population and the archive.
    With ``novelty_weight`` w in (0, 1) programs are ranked on
    w * novelty_rank + (1 - w) * fitness_rank (both normalised to [0, 1])."""

    method: Literal["truncation", "lexicase", "novelty", "random"] = "truncation"
    rank: Literal["fitness", "success"] = "fitness"
    k: int = Field(15, ge=1)
    novelty_weight: float = Field(1.0, ge=0, le=1)
    archive_threshold: float = Field(20.0, gt=0)  # cm; adapts as the archive grows
    archive_max_additions: int = Field(4, ge=1)  # per generation before the threshold rises


SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]*")
"""A config name becomes one folder name (runs/<name>-..., a sweep's <name>/): one path component."""


def check_name(name: str) -> str:
    if not SAFE_NAME.fullmatch(name):
        raise ValueError(f"{name!r} cannot name a folder (letters, digits, . _ + - only, not starting with . _ + -)")
    return name


Sha256 = Annotated[str, Field(pattern=SHA256_PATTERN)]


def _hash_kind(value: Any) -> str | None:
    return "<files>" if isinstance(value, list) else "<file>"


# Tagged like ``maze``, so an error is the one of the form given (a list's bad item, not "expected
# a string"), and the key path names no union member the user never wrote.
HashSetting = Annotated[
    Union[Annotated[Sha256, Tag("<file>")], Annotated[list[Sha256], Tag("<files>")]],
    Discriminator(_hash_kind),
]


def _maze_kind(value: Any) -> str | None:
    if isinstance(value, str):
        return "<file>"
    if isinstance(value, list):
        return "<files>"
    return "<family>" if isinstance(value, (dict, MazeFamily)) else None  # a dict read, a model written


MazeSetting = Annotated[
    Union[
        Annotated[str, Tag("<file>")],
        Annotated[list[str], Field(min_length=1), Tag("<files>")],  # several: every trial runs in each
        Annotated[MazeFamily, Tag("<family>")],  # generated mazes (dogbot.maze.family)
    ],
    Discriminator(_maze_kind, custom_error_type="maze_kind",
                  custom_error_message="expected a maze file, a list of them, or a maze family (a mapping)"),
]


class ExperimentConfig(Schema):
    name: str = ""  # "": the config file's stem
    seed: int = Field(0, ge=0)
    maze: MazeSetting
    maze_sha256: HashSetting | None = None
    robot: RobotConfig = RobotConfig()
    episode: EpisodeConfig = EpisodeConfig()
    fitness: FitnessConfig = FitnessConfig()
    gp: GPConfig = GPConfig()
    evolution: EvolutionConfig = EvolutionConfig()
    init: InitConfig = InitConfig()
    evaluation: EvaluationConfig = EvaluationConfig()
    selection: SelectionConfig = SelectionConfig()
    twin: TwinSettings = TwinSettings()  # the MuJoCo twin's body (docs/twin.md)

    @field_validator("name")
    @classmethod
    def _one_path_component(cls, name: str) -> str:
        return check_name(name) if name else name

    @model_validator(mode="after")
    def _consistent(self) -> "ExperimentConfig":
        if self.family is not None and self.maze_sha256 is not None:
            raise ValueError("maze_sha256: a maze family has no files to hash")
        if isinstance(self.maze_sha256, list) and len(self.maze_sha256) != len(self.maze_files()):
            raise ValueError(f"maze_sha256: {len(self.maze_sha256)} hashes for {len(self.maze_files())} mazes")
        if self.selection.method == "lexicase" and self.evolution.most_trials != self.evolution.trials:
            # Lexicase compares programs case by case: all need the same trials.
            raise ValueError("evolution.goal_trials: lexicase selection needs the same trials for every program")
        if self.evolution.race and self.selection.method not in ("truncation", "random"):
            # The race's bounds are on the truncation ranking; other methods choose otherwise.
            raise ValueError(f"evolution.race: racing works with truncation selection, not {self.selection.method}")
        return self

    def to_dict(self) -> dict[str, Any]:
        """Every value, defaults filled in, as plain YAML-able data."""
        return self.model_dump(mode="json")

    @property
    def family(self) -> MazeFamily | None:
        """The maze family, when ``maze:`` is one."""
        return self.maze if isinstance(self.maze, MazeFamily) else None

    def maze_files(self) -> list[str]:
        """The maze file(s), always as a list (none for a maze family)."""
        if isinstance(self.maze, MazeFamily):
            return []
        return [self.maze] if isinstance(self.maze, str) else list(self.maze)

    @property
    def mazes_per_evaluation(self) -> int:
        """The mazes an evaluation runs each of its trial seeds in: a family's draw of
        ``per_generation``, else every maze file."""
        family = self.family
        return family.per_generation if family is not None else len(self.maze_files())

    def with_drawn(self, seeds: Sequence[int]) -> "ExperimentConfig":
        """A maze family's config standing for the family's mazes ``seeds`` (maze.drawn)."""
        assert isinstance(self.maze, MazeFamily)
        return self.model_copy(update={"maze": self.maze.model_copy(update={"drawn": list(seeds)})})

    def maze_hashes(self) -> list[str | None]:
        """The expected sha256 of each maze file (None: not checked)."""
        if isinstance(self.maze_sha256, list):
            return list(self.maze_sha256)
        return [self.maze_sha256] * len(self.maze_files())

    def with_mazes(self, files: list[str], hashes: list[str] | None = None) -> "ExperimentConfig":
        """This config with other maze paths (and hashes), one string when there is one maze.
        A maze family has no files: it stays as it is."""
        if self.family is not None:
            return self
        update: dict[str, Any] = {"maze": files[0] if len(files) == 1 and isinstance(self.maze, str) else list(files)}
        if hashes is not None:
            update["maze_sha256"] = hashes[0] if isinstance(update["maze"], str) else list(hashes)
        return self.model_copy(update=update)

    def for_maze(self, index: int) -> "ExperimentConfig":
        """A one-maze config for maze ``index`` (validation reports each maze on its own)."""
        if self.family is not None:
            return self.with_drawn([self.family.drawn[index]])
        return self.model_copy(update={"maze": self.maze_files()[index], "maze_sha256": self.maze_hashes()[index]})


def parse_config(data: Any, source: str | Path) -> ExperimentConfig:
    if not isinstance(data, dict):
        raise ConfigError("expected a mapping of config sections", source=source)
    try:
        return ExperimentConfig.model_validate(data)
    except ValidationError as error:
        raise config_error_from(error, source) from None


def load_config(path: str | Path, overrides: dict[str, Any] | None = None,
                flags: dict[str, Any] | None = None) -> ExperimentConfig:
    """Load a config file. Maze and seed_from paths are relative to the config file (those
    of ``overrides``, typed on the command line, to the working directory);
    ``name`` defaults to the file's stem. ``overrides`` (``--set``) and ``flags``
    (options such as ``--generations``, which win) map dotted keys to values.
    Every override is checked, also one that a flag replaces: a typo in ``--set``
    is an error even when it would not matter."""
    path = Path(path)
    data, _ = read_yaml(path)
    if isinstance(data, dict) and "maze" not in data and ({"start", "grid"} & data.keys()):
        raise ConfigError("a maze, not a config: a config names it under maze: (or give a shipped config such as "
                          "maze1)", source=path)
    overrides = _from_working_directory(overrides or {})
    config = _parse_with(data, path, overrides)
    if flags:
        config = _parse_with(data, path, {**(overrides or {}), **flags})

    def beside(name: str) -> str:
        return name if Path(name).is_absolute() else str(path.parent / name)

    updates: dict[str, Any] = {"maze": config.with_mazes([beside(m) for m in config.maze_files()]).maze}
    if config.init.seed_from:
        # Absolute, so the resolved config stored in a run folder still points at them.
        seeds = [str(Path(beside(s)).resolve()) for s in config.init.seed_from]
        updates["init"] = config.init.model_copy(update={"seed_from": seeds})
    if not config.name:
        try:
            updates["name"] = check_name(path.stem)
        except ValueError as error:
            raise ConfigError(f"the file name gives the default: {error}; set name:", source=path, key="name") from None
    config = config.model_copy(update=updates)
    if "maze" in overrides:
        check_maze_exists(config, "--set")
    return config


def _from_working_directory(overrides: dict[str, Any]) -> dict[str, Any]:
    """``overrides`` with their file paths made absolute from the working directory, where the
    user typed them: ``maze`` (a path, or the name of a shipped maze such as ``maze2-uturn``; a
    family given as a mapping is no path) and ``init.seed_from``."""
    def here(value: Any, key: str, shipped: bool) -> Any:
        if isinstance(value, list):
            return [here(item, f"{key}[{i}]", shipped) for i, item in enumerate(value)]
        if not isinstance(value, str) or Path(value).is_absolute():
            return value
        if shipped and not Path(value).exists():
            try:
                return str(resolve_maze(value))
            except ConfigError as error:
                raise ConfigError(f"{value}: {error.message}", source="--set", key=key) from None
        return str(Path.cwd() / value)

    shipped = {"maze": True, "init.seed_from": False}
    return {key: here(value, key, shipped[key]) if key in shipped else value for key, value in overrides.items()}


def check_maze_exists(config: ExperimentConfig, source: str | Path, key_prefix: str = "") -> None:
    """The maze file's own errors name the maze; a missing one is the config's problem: name both."""
    files = config.maze_files()
    for i, path in enumerate(files):
        if not Path(path).is_file():
            key = f"{key_prefix}maze" + (f"[{i}]" if not isinstance(config.maze, str) else "")
            raise ConfigError(f"{path}: no such maze file", source=source, key=key)


def _apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> None:
    """Set each dotted key. Another maze drops the stored maze's hash, as ``--maze`` does: the
    hash names the file it was taken of, so it would call the new maze a changed old one."""
    if "maze" in overrides and "maze_sha256" not in overrides:
        data.pop("maze_sha256", None)
    for dotted, value in overrides.items():
        set_dotted(data, dotted, value)


def _parse_with(data: Any, path: Path, overrides: dict[str, Any]) -> ExperimentConfig:
    if isinstance(data, dict):
        data = dict(data)
        _apply_overrides(data, overrides)
    try:
        return parse_config(data, path)
    except ConfigError as error:
        raise _blame_overrides(error, overrides) from None


def _blame_overrides(error: ConfigError, overrides: dict[str, Any]) -> ConfigError:
    """A problem in a value that came from ``--set`` names ``--set``, not the config file."""
    key = error.key or ""
    for dotted in overrides:
        if key == dotted or key.startswith((f"{dotted}.", f"{dotted}[")):
            return ConfigError(error.message, source="--set", key=key)
    if key and any(dotted.startswith(f"{key}.") for dotted in overrides):
        return ConfigError(error.message, source=f"{error.source} with --set", key=key)
    return error


def set_dotted(data: dict[str, Any], dotted: str, value: Any) -> None:
    """``data`` with ``dotted`` (``gp.population``) set to ``value``; a missing section is made.
    A section that holds something else is refused, not replaced (its own error would be lost)."""
    *parents, last = dotted.split(".")
    node = data
    for depth, key in enumerate(parents):
        child = node.get(key)
        if child is not None and not isinstance(child, dict):
            where = ".".join(parents[: depth + 1])
            raise ConfigError(f"cannot be set: {where} is {describe(child)}, not a mapping", source="--set", key=dotted)
        child = dict(child or {})
        node[key] = child
        node = child
    node[last] = value


def with_overrides(config: ExperimentConfig, overrides: dict[str, Any], source: str | Path) -> ExperimentConfig:
    """``config`` with dotted keys changed and validated again (``--set robot.gait.FORW.turn=-0.16``)."""
    data = config.to_dict()
    _apply_overrides(data, overrides)
    return parse_config(data, source)


def parse_settings(settings: Sequence[str]) -> dict[str, Any]:
    """``["gp.offspring=1000"]`` -> ``{"gp.offspring": 1000}`` (values parsed as YAML scalars)."""
    parsed: dict[str, Any] = {}
    for item in settings:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"expected KEY=VALUE, got {item!r}", source="--set")
        if "" in (part.strip() for part in key.split(".")):
            raise UsageError(f"{key.strip()!r}: an empty name between dots", source="--set")
        try:
            parsed[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError as error:
            problem = getattr(error, "problem", None) or "not a YAML value"
            raise UsageError(f"{value!r}: {problem}", source="--set", key=key.strip()) from None
        except (RecursionError, ValueError) as error:
            raise UsageError(unreadable_value(error), source="--set", key=key.strip()) from None
    # Files made absolute here, where the user typed them: a sweep stores these settings and its
    # Dask workers, in other working directories, read them again.
    return _from_working_directory(parsed)
