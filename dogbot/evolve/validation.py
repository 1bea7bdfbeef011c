"""Validation: how often a program reaches the goal on noise that evolution never saw.

A program that reached the goal in its evolution trials may have been lucky.
Validation re-runs it on ``trials`` episodes per maze whose noise seeds come
from a stream of their own (``validation_seed``): evolution (stream 0) and
confirmation (stream 1) seeds are 32-bit values, validation seeds lie above
2**32, so no episode can be shared. The seeds depend only on the validation
seed and the trial number, so every program, every run and every number of
workers sees the same episodes.

A maze family is validated in many test mazes; there a program passes when it
passes (``min_rate``) in at least ``min_mazes`` of them (``ValidationResult.passes``),
and the block's ``family`` part says in how many it did, the mean rate over the
mazes and the worst maze, with Wilson intervals.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Callable, Hashable, Sequence
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from dogbot.binomial import wilson_interval
from dogbot.config import ExperimentConfig
from dogbot.errors import DogbotError
from dogbot.evolve.pool import chunk_keys, start_workers
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import controller_for
from dogbot.interrupt import check_interrupt, ignore_interrupts

VALIDATION_STREAM = 2
DEFAULT_VALIDATION_SEED = 0
_SEED_OFFSET = 2**32  # above every episode_seed value (uint32)


def validation_seed(seed: int, trial: int) -> int:
    """The noise seed of validation episode ``trial``."""
    return _SEED_OFFSET + episode_seed(seed, 0, trial, stream=VALIDATION_STREAM)


@dataclass(frozen=True)
class Episode:
    """One validation episode: where it ran, how it ended, and its path when recorded."""

    maze: int  # index into the experiments validated
    seed: int
    stop_reason: str  # "goal", "dead" or "time", as the episode runner says
    steps: int
    path: tuple[tuple[float, float], ...] | None = None  # start pose first


@dataclass(frozen=True)
class Counts:
    """Success and the ways of failing, over a set of episodes."""

    trials: int
    successes: int
    dead: int  # ended by repeating one action too long
    timed_out: int  # ended by the step limit
    goal_steps: tuple[int, ...]  # steps to the goal, one per success

    @classmethod
    def of(cls, episodes: Sequence[Episode]) -> "Counts":
        reasons = [e.stop_reason for e in episodes]
        return cls(
            trials=len(episodes),
            successes=reasons.count("goal"),
            dead=reasons.count("dead"),
            timed_out=reasons.count("time"),
            goal_steps=tuple(e.steps for e in episodes if e.stop_reason == "goal"),
        )

    @property
    def rate(self) -> float:
        return self.successes / self.trials

    @property
    def interval(self) -> tuple[float, float]:
        """The Wilson 95 % interval of the rate."""
        return wilson_interval(self.successes, self.trials)

    @property
    def mean_steps(self) -> float | None:
        return statistics.fmean(self.goal_steps) if self.goal_steps else None

    @property
    def median_steps(self) -> float | None:
        return float(statistics.median(self.goal_steps)) if self.goal_steps else None

    @property
    def dead_share(self) -> float:
        return self.dead / self.trials

    @property
    def time_share(self) -> float:
        return self.timed_out / self.trials

    def to_json(self) -> dict[str, Any]:
        low, high = self.interval
        return {
            "trials": self.trials,
            "successes": self.successes,
            "rate": self.rate,
            "interval": [low, high],
            "mean_steps": self.mean_steps,
            "median_steps": self.median_steps,
            "dead": self.dead_share,
            "time": self.time_share,
        }


@dataclass(frozen=True)
class MazeCounts(Counts):
    name: str = ""
    sha256: str = ""

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "sha256": self.sha256, **super().to_json()}


@dataclass(frozen=True)
class ValidationResult(Counts):
    """All episodes together; ``mazes`` breaks them down per maze (one entry per experiment)."""

    seed: int = DEFAULT_VALIDATION_SEED
    stream: int = VALIDATION_STREAM
    mazes: tuple[MazeCounts, ...] = ()
    episodes: tuple[Episode, ...] = ()  # every episode, with paths when asked for

    def passed_mazes(self, min_rate: float) -> int:
        return sum(m.rate >= min_rate for m in self.mazes)

    def passes(self, min_rate: float, min_mazes: float = 1.0) -> bool:
        """Robust enough: at least ``min_rate`` of the episodes reach the goal on every maze,
        or on at least the share ``min_mazes`` of them."""
        return self.passed_mazes(min_rate) >= mazes_needed(len(self.mazes), min_mazes)

    def worst(self) -> MazeCounts:
        """The maze with the lowest rate (the first of equals)."""
        return min(self.mazes, key=lambda m: m.rate)

    def to_json(self, min_rate: float | None = None, min_mazes: float | None = None) -> dict[str, Any]:
        """The ``validation`` block of a program record; with ``min_rate`` it also says whether it
        passed, with ``min_mazes`` (a maze family) in what share of the mazes."""
        block = {"seed": self.seed, "stream": self.stream, **super().to_json()}
        block["mazes"] = [m.to_json() for m in self.mazes]
        if min_rate is not None:
            block["min_rate"] = min_rate
            block["passed"] = self.passes(min_rate, 1.0 if min_mazes is None else min_mazes)
            if min_mazes is not None:
                block["family"] = self.family_json(min_rate, min_mazes)
        return block

    def family_json(self, min_rate: float, min_mazes: float) -> dict[str, Any]:
        passed, count = self.passed_mazes(min_rate), len(self.mazes)
        worst = self.worst()
        return {
            "mazes": count,
            "passed": passed,
            "share": passed / count,
            "interval": list(wilson_interval(passed, count)),
            "min_mazes": min_mazes,
            "mean_rate": statistics.fmean(m.rate for m in self.mazes),
            "worst": {"name": worst.name, "rate": worst.rate, "interval": list(worst.interval)},
        }


def mazes_needed(count: int, share: float) -> int:
    """The mazes a program must pass, out of ``count``, to pass in the share ``share``."""
    return math.ceil(share * count - 1e-9)


def summary(block: dict[str, Any]) -> str:
    """One line for people, from a ``validation`` block: "reaches the goal in 93/100 fresh episodes (...)"."""
    low, high = block["interval"]
    text = (
        f"reaches the goal in {block['successes']}/{block['trials']} fresh episodes "
        f"({block['rate']:.0%}, 95 % CI {low:.0%}-{high:.0%})"
    )
    family = block.get("family")
    if family is not None:
        low, high = family["interval"]
        text += (f"; passes in {family['passed']}/{family['mazes']} test mazes ({family['share']:.0%}, "
                 f"95 % CI {low:.0%}-{high:.0%}), worst {family['worst']['rate']:.0%}")
        if "passed" in block:
            text += ", passes" if block["passed"] else f", below the {family['min_mazes']:.0%} of mazes needed"
    elif "passed" in block:
        text += ", passes" if block["passed"] else f", below the {block['min_rate']:.0%} needed"
    return text


# -- running the episodes ------------------------------------------------------
Task = tuple[Hashable, int, int]  # (behaviour key, experiment index, seed)
Progress = Callable[[int, int], None]  # (episodes done, episodes in all)


def _run(experiment: Experiment, task: Task, record: bool) -> Episode:
    key, maze, seed = task
    result = experiment.run(controller_for(key), seed, record=record)
    path = None
    if record:
        path = ((result.start.x, result.start.y), *((s.after.x, s.after.y) for s in result.trajectory))
    return Episode(maze, seed, result.stop_reason, result.time, path)


@lru_cache(maxsize=8)
def _worker_experiment(config_json: str, body_kind: str) -> Experiment:
    return Experiment.from_config(ExperimentConfig.model_validate(json.loads(config_json)), body_kind=body_kind)


def _run_chunk(configs: tuple[tuple[str, str], ...], tasks: list[Task], record: bool) -> list[Episode]:
    return [_run(_worker_experiment(*configs[task[1]]), task, record) for task in tasks]


def _check(experiments: Sequence[Experiment], trials: int) -> None:
    if trials < 1:
        raise ValueError("validation needs at least one trial")
    if not experiments:
        raise ValueError("validation needs at least one experiment")


def _result(experiments: Sequence[Experiment], episodes: list[Episode], seed: int, keep: bool) -> ValidationResult:
    mazes = tuple(
        MazeCounts(**vars(Counts.of([e for e in episodes if e.maze == m])), name=x.maze.name, sha256=x.maze.sha256)
        for m, x in enumerate(experiments)
    )
    return ValidationResult(**vars(Counts.of(episodes)), seed=seed, mazes=mazes, episodes=tuple(episodes) if keep else ())


def validate(
    experiments: Sequence[Experiment],
    key: Hashable,
    trials: int,
    *,
    seed: int = DEFAULT_VALIDATION_SEED,
    workers: int = 1,
    trajectories: bool = False,
) -> ValidationResult:
    """Run the program with behaviour ``key`` on ``trials`` validation episodes in
    every experiment (the same seeds in each). Each episode depends only on its
    maze and seed, so the result is the same for any ``workers``."""
    return validate_all(experiments, [key], trials, seed=seed, workers=workers, trajectories=trajectories)[0]


def validate_all(
    experiments: Sequence[Experiment],
    keys: Sequence[Hashable],
    trials: int,
    *,
    seed: int = DEFAULT_VALIDATION_SEED,
    workers: int = 1,
    trajectories: bool = False,
    progress: Progress | None = None,
) -> list[ValidationResult]:
    """``validate`` for several programs at once, sharing one process pool.
    ``progress`` is told (0, total) before the first episode, then (done, total) as they finish."""
    _check(experiments, trials)
    seeds = [validation_seed(seed, t) for t in range(trials)]
    # Maze by maze, so that a worker builds few experiments (a family's test mazes are many).
    order = [(i, m, s) for m in range(len(experiments)) for i in range(len(keys)) for s in seeds]
    tasks = [(keys[i], m, s) for i, m, s in order]
    tell = _counter(progress, len(tasks))
    if workers <= 1 or len(tasks) < 2:
        ran = []
        for task in tasks:
            check_interrupt()
            ran.append(_run(experiments[task[1]], task, trajectories))
            tell(1)
    else:
        ran = _run_in_pool(experiments, tasks, workers, trajectories, tell)
    per_key: list[list[Episode]] = [[] for _ in keys]
    for (i, _, _), episode in zip(order, ran):
        per_key[i].append(episode)
    return [_result(experiments, episodes, seed, trajectories) for episodes in per_key]


def screen(
    experiments: Sequence[Experiment],
    key: Hashable,
    trials: int,
    min_rate: float,
    *,
    seed: int = DEFAULT_VALIDATION_SEED,
    min_mazes: float = 1.0,
) -> tuple[ValidationResult | None, int]:
    """``validate`` in this process, giving up on a maze as soon as it can no longer
    reach ``min_rate``, and on the program as soon as too many mazes have failed to
    leave ``min_mazes`` of them: most candidates fail within a few episodes. Returns
    the full result when it passes (else None) and the episodes run."""
    _check(experiments, trials)
    seeds = [validation_seed(seed, t) for t in range(trials)]
    spare = len(experiments) - mazes_needed(len(experiments), min_mazes)  # mazes it may fail
    episodes: list[Episode] = []
    given_up: list[tuple[int, int]] = []  # (maze, episodes run there)
    for m, experiment in enumerate(experiments):
        successes = 0
        for t, s in enumerate(seeds):
            check_interrupt()
            episode = _run(experiment, (key, m, s), False)
            episodes.append(episode)
            successes += episode.stop_reason == "goal"
            # The best this maze can still do, computed as ``passes`` computes the rate.
            if (successes + trials - t - 1) / trials < min_rate:
                spare -= 1
                given_up.append((m, t + 1))
                break
        if spare < 0:
            return None, len(episodes)
    # It passes: run the rest of the mazes it failed, so that its block counts every
    # episode, as ``validate`` would.
    for m, done in given_up:
        episodes += [_run(experiments[m], (key, m, s), False) for s in seeds[done:]]
    result = _result(experiments, episodes, seed, False)
    assert result.passes(min_rate, min_mazes)
    return result, len(episodes)


def _counter(progress: Progress | None, total: int) -> Callable[[int], None]:
    """What to call with each batch of finished episodes: tells ``progress`` the running count."""
    done = 0

    def tell(finished: int) -> None:
        nonlocal done
        done += finished
        if progress is not None:
            progress(done, total)

    if total:
        tell(0)
    return tell


def _run_in_pool(experiments: Sequence[Experiment], tasks: list[Task], workers: int, record: bool,
                 tell: Callable[[int], None]) -> list[Episode]:
    configs = tuple((json.dumps(x.config.to_dict(), sort_keys=True), x.body_kind) for x in experiments)
    chunks = chunk_keys(tasks, workers)  # a task is one episode
    episodes: list[Episode] = []
    try:
        with start_workers(workers, ignore_interrupts) as pool:
            n = len(chunks)
            for part in pool.map(_run_chunk, [configs] * n, chunks, [record] * n):
                check_interrupt()
                episodes.extend(part)
                tell(len(part))
    except BrokenProcessPool:
        check_interrupt()
        raise DogbotError("a validation worker process died") from None
    return episodes
