"""A maze family's draws: the training mazes of each generation, the test mazes, and which
layouts the family keeps.

Training (common random numbers, as the noise seeds are): generation g of a run
evaluates every program in the same ``maze.per_generation`` mazes, drawn afresh
from ``maze.train`` by a generator seeded with (run seed, generation) alone, so
the draw is the same for any number of workers and after a resume, and no
program can learn one maze by heart.

Testing: validation runs in the test range's seeds in order, the first
``evolution.validation.mazes`` distinct test layouts that the family keeps, so
every program of every run is measured in the same unseen mazes. Train and test
are disjoint by layout (``MazeFamily.split_of``), not only by seed: small grids
have few layouts, and the train range would hold every test maze otherwise.

Solvability. The robot drifts right (FORW: a ~1 m arc), and a reactive
program has one action for each set of touches, so some layouts no reactive
program solves: a U-turn round the free end of a thin wall, say, where the
drift arc swings wide past the branch. Rules on the geometry would have to
know the gait, and the gait is about to change (LEFT, RIGHT and BACK from the
MuJoCo twin), so a family instead may keep only the layouts that one of the
hand-written reference programs (dogbot.evolve.reference) solves: ``solvable``
asks that one of its ``programs`` reach the goal in at least ``min_rate`` of
``trials`` probe episodes. That is a *selection* of the generator's layouts,
made with the config's own robot and episode settings: it leaves out layouts
that may be solvable by a program the references do not know, and it favours
the reference programs, which pass every kept maze at least at ``min_rate`` by
construction (so a comparison with them on a selected family is tilted their
way). Without ``solvable`` every layout is kept. ``rejection`` measures the
share rejected (benchmarks/bench_solvable.py).
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dogbot.config import ExperimentConfig
from dogbot.errors import ConfigError
from dogbot.evolve.reference import NAMED_PROGRAMS, program_key
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import controller_for
from dogbot.maze.family import MazeFamily
from dogbot.vocabulary import SIM

MAZE_STREAM = 5  # the SeedSequence stream of the training draws
PROBE_STREAM = 6  # episode_seed stream of the solvability probes
DRAWS_PER_MAZE = 200  # candidates drawn per maze wanted before giving up on a family


def _family(config: ExperimentConfig) -> MazeFamily:
    family = config.family
    if family is None:
        raise ValueError("not a maze family config")
    return family


def _probe_settings(config: ExperimentConfig) -> str:
    """What a layout's verdict depends on: the generator, the filter, the robot and the episode."""
    family = _family(config)
    return json.dumps({"family": family.model_dump(mode="json", exclude={"train", "test", "per_generation", "drawn"}),
                       "robot": config.robot.model_dump(mode="json"), "episode": config.episode.model_dump(mode="json")},
                      sort_keys=True)


@dataclass(frozen=True)
class Verdict:
    seed: int
    kept: bool
    rates: dict[str, float]  # reference program -> its share of goals over the probes it ran
    episodes: int


def probe(config: ExperimentConfig, seed: int) -> Verdict:
    """Run the ``solvable`` filter on maze ``seed``: each reference program in turn, each
    stopping as soon as it has passed or cannot pass any more."""
    family = _family(config)
    spec = family.solvable
    if spec is None:
        return Verdict(seed, True, {}, 0)
    experiment = Experiment.from_config(config.with_drawn([seed]))
    need = math.ceil(spec.min_rate * spec.trials - 1e-9)
    rates, episodes = {}, 0
    for name in spec.programs:
        controller = controller_for(program_key(NAMED_PROGRAMS[name]))
        successes = failures = 0
        while successes < need and failures <= spec.trials - need:
            result = experiment.run(controller, episode_seed(seed, 0, successes + failures, PROBE_STREAM), record=False)
            successes += result.is_goal
            failures += not result.is_goal
        episodes += successes + failures
        rates[name] = successes / (successes + failures)
        if successes >= need:
            return Verdict(seed, True, rates, episodes)
    return Verdict(seed, False, rates, episodes)


_KEPT: dict[tuple[str, int], bool] = {}
_KEPT_MAX = 100_000  # verdicts remembered per process


def kept(config: ExperimentConfig, seed: int) -> bool:
    """Does the family keep maze ``seed``? (Remembered: draws come back in every process.)"""
    if _family(config).solvable is None:
        return True
    key = (_probe_settings(config), seed)
    verdict = _KEPT.get(key)
    if verdict is None:
        if len(_KEPT) >= _KEPT_MAX:
            _KEPT.clear()
        verdict = _KEPT[key] = probe(config, seed).kept
    return verdict  # (not read back: another thread may clear the memo in between)


def _give_up(config: ExperimentConfig, found: int, wanted: int, tried: int, key: str) -> ConfigError:
    family = _family(config)
    fixes = ["widen the range"] if family.test_share is None else ["use larger grids (few layouts are small ones)",
                                                                   "change maze.test_share"]
    if family.solvable is not None:
        fixes.append("relax maze.solvable")
    kind = "mazes" if family.test_share is None else f"distinct {key.rsplit('.', 1)[-1]} layouts"
    return ConfigError(f"the family gives only {found} {kind} in {tried} seeds tried, {wanted} are needed: "
                       + ", or ".join(fixes), key=key)


def in_split(config: ExperimentConfig, seed: int, split: str) -> bool:
    """May maze ``seed`` serve ``split``: is its layout that split's (cheap, asked first) and kept?"""
    return _family(config).split_of(seed) == split and kept(config, seed)


def draw_seeds(config: ExperimentConfig, rng: np.random.Generator, count: int, split: str = "train") -> list[int]:
    """``count`` seeds of the family's ``split`` range ("train" or "test") with distinct layouts of
    that split that it keeps, drawn uniformly by ``rng``, in draw order (generation draws; the
    Gymnasium environment's resets)."""
    family = _family(config)
    first, last = family.seeds(split)
    chosen: list[int] = []
    taken: set[str] = set()
    tried = 0
    while len(chosen) < count:
        if tried >= DRAWS_PER_MAZE * count:
            raise _give_up(config, len(chosen), count, tried, f"maze.{split}")
        seed = int(rng.integers(first, last, endpoint=True))
        tried += 1
        if _takes(config, seed, split, taken):
            chosen.append(seed)
    return chosen


def _takes(config: ExperimentConfig, seed: int, split: str, taken: set[str]) -> bool:
    """Whether maze ``seed`` serves ``split`` with a layout (or, under the seed split, a seed)
    not in ``taken``; if so it is added there. Draws and test mazes take each once."""
    key = _family(config).draw_key(seed)
    if key in taken or not in_split(config, seed, split):
        return False
    taken.add(key)
    return True


def generation_seeds(config: ExperimentConfig, generation: int) -> list[int]:
    """The training mazes of ``generation``: seeds of maze.train with distinct training layouts, in draw order."""
    rng = np.random.default_rng(np.random.SeedSequence([config.seed, MAZE_STREAM, generation]))
    return draw_seeds(config, rng, _family(config).per_generation)


def held_out_seeds(config: ExperimentConfig, count: int, skip: int = 0) -> list[int]:
    """The test mazes: the first ``count`` seeds of maze.test with distinct test layouts that the
    family keeps, after its first ``skip`` (the test mazes a run's validation gate chose its winner
    on are not unseen by that winner). Distinct, so no maze counts twice and none skipped comes back."""
    family = _family(config)
    first, last = family.test
    wanted = skip + count
    chosen: list[int] = []
    taken: set[str] = set()
    seed = first
    while len(chosen) < wanted:
        if seed > last or seed - first >= DRAWS_PER_MAZE * wanted:
            raise _give_up(config, len(chosen), wanted, seed - first, "maze.test")
        if _takes(config, seed, "test", taken):
            chosen.append(seed)
        seed += 1
    return chosen[skip:]


def generation_experiment(experiment: Experiment, generation: int) -> Experiment:
    """The experiment generation ``generation`` is evaluated in: for a family its draw,
    else ``experiment`` itself."""
    if experiment.config.family is None:
        return experiment
    drawn = Experiment.from_config(experiment.config.with_drawn(generation_seeds(experiment.config, generation)))
    drawn.score = experiment.score  # a custom fitness scores every generation's draw
    return drawn


class GenerationDraws:
    """``generation_experiment`` for one run, keeping the last draw: a family's draw is built once
    per generation (or baseline round), however many programs that generation scores."""

    def __init__(self, experiment: Experiment) -> None:
        self.experiment = experiment
        self._last: tuple[int, Experiment] | None = None

    def __call__(self, generation: int) -> Experiment:
        if self._last is None or self._last[0] != generation:
            self._last = (generation, generation_experiment(self.experiment, generation))
        return self._last[1]


def run_experiment(config: ExperimentConfig, source: str | None = None) -> Experiment:
    """The experiment a run is made for: its mazes, or for a family generation 0's draw
    (each generation then draws its own: ``generation_experiment``)."""
    if config.family is None:
        return Experiment.from_config(config, source)
    try:
        seeds = generation_seeds(config, 0)
    except ConfigError as error:
        raise ConfigError(error.message, source=source, key=error.key) from None
    return Experiment.from_config(config.with_drawn(seeds))


def entry_experiment(config: ExperimentConfig, entry: dict[str, Any]) -> Experiment:
    """The experiment a stored entry's trials ran in (a family: the mazes of its generation)."""
    if config.family is None:
        return Experiment.from_config(config)
    return Experiment.from_config(config.with_drawn(entry["mazes"]))


def held_out_experiments(config: ExperimentConfig, count: int, body_kind: str = SIM, skip: int = 0,
                         source: str | None = None, key_prefix: str = "") -> list[Experiment]:
    """One single-maze experiment per test maze (validation reports each maze), on ``body_kind``;
    the ``count`` kept test mazes after the first ``skip``. ``source`` and ``key_prefix``: where
    the family was written (a config file, or ``config.`` inside a record), for errors."""
    try:
        seeds = held_out_seeds(config, count, skip)
    except ConfigError as error:
        key = f"{key_prefix}{error.key}" if error.key else None
        raise ConfigError(error.message, source=source or error.source, key=key) from None
    return Experiment.from_config(config.with_drawn(seeds), body_kind=body_kind).per_maze()


def check_test_mazes(config: ExperimentConfig, source: str | Path, given: Collection[str] = ()) -> None:
    """A maze family's test range must hold the validation's test mazes. Checked before a run
    or sweep starts, since the mazes are drawn only when the first candidate (or the run's end)
    needs them: a bad range would fail a whole evolution late, and its resume every time.
    ``given``: the keys set with --set, which is blamed when one of them is the family's or the validation's."""
    if config.family is None:
        return
    try:
        held_out_seeds(config, config.evolution.validation.mazes)
    except ConfigError as error:
        blamed = any(key.split(".")[0] == "maze" or key.startswith("evolution.validation") for key in given)
        raise ConfigError(error.message, source="--set" if blamed else source, key=error.key) from None


def validation_experiments(experiment: Experiment) -> list[Experiment]:
    """Where a run's programs are validated: each of its mazes on its own; for a maze family,
    its first ``evolution.validation.mazes`` test mazes; on ``evolution.validation.body``."""
    config = experiment.config
    body = config.evolution.validation.body
    if config.family is not None:
        return held_out_experiments(config, config.evolution.validation.mazes, body)
    return dataclasses.replace(experiment, body_kind=body).per_maze()


def min_mazes(config: ExperimentConfig) -> float | None:
    """A maze family's share of test mazes a program must pass (None: every maze, as for files)."""
    return config.evolution.validation.min_mazes if config.family is not None else None


@dataclass(frozen=True)
class Rejection:
    """Of ``tried`` layouts, those the family's ``solvable`` filter rejects."""

    verdicts: tuple[Verdict, ...]

    @property
    def rejected(self) -> int:
        return sum(not v.kept for v in self.verdicts)

    @property
    def share(self) -> float:
        return self.rejected / len(self.verdicts)


def rejection(config: ExperimentConfig, seeds: Sequence[int]) -> Rejection:
    """The filter's verdict on each of ``seeds`` (the measurement of the rejected share)."""
    return Rejection(tuple(probe(config, seed) for seed in seeds))
