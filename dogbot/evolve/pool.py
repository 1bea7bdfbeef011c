"""The local process pool: distinct behaviours scored on this machine's cores.

Each evaluation depends only on the program and the noise seeds, never on which
worker ran it (``dogbot.evolve.scoring``), so results are the same for any
number of workers. Tasks are cut largest first (``chunk_keys``), and all
trials of a program stay in one task.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Hashable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from functools import lru_cache
from typing import Any

from dogbot.config import ExperimentConfig
from dogbot.episode.fitness import FitnessFunction
from dogbot.errors import DogbotError
from dogbot.evolve.scoring import Evaluation, evaluate_key
from dogbot.experiment import Experiment
from dogbot.interrupt import check_interrupt, ignore_interrupts
from dogbot.lifeline import die_with_parent

_WORKER_EXPERIMENT: Experiment | None = None


def _init_worker(config: dict[str, Any], score: FitnessFunction | None) -> None:
    global _WORKER_EXPERIMENT
    ignore_interrupts()
    _WORKER_EXPERIMENT = Experiment.from_config(ExperimentConfig.model_validate(config))
    _WORKER_EXPERIMENT.score = score


@lru_cache(maxsize=4)
def _other_experiment(config_json: str) -> Experiment:
    """An experiment other than the pool's own (a maze family's generation), built once per worker."""
    return Experiment.from_config(ExperimentConfig.model_validate_json(config_json))


def _evaluate_chunk(keys: list[Hashable], seeds: tuple[int, ...], config_json: str | None = None) -> list[Evaluation]:
    assert _WORKER_EXPERIMENT is not None
    experiment = _WORKER_EXPERIMENT
    if config_json is not None:
        experiment = _other_experiment(config_json)
        experiment.score = _WORKER_EXPERIMENT.score  # a family's generation is scored as the run is
    return [evaluate_key(experiment, key, seeds) for key in keys]


GUIDED_SHARE = 2
"""Each task takes 1/(GUIDED_SHARE x workers) of the programs not yet handed out."""


def chunk_keys(keys: Sequence[Hashable], slots: int, *, share: int = GUIDED_SHARE) -> list[list[Hashable]]:
    """``keys`` cut into consecutive chunks for ``slots`` parallel workers, largest first.

    Guided self-scheduling: each chunk is 1/(``share`` x ``slots``) of the keys
    not yet cut, so the first tasks are big and the last ones hold a single key.
    The workers take the next task as they come free, so they finish within one
    small task of each other, and the round trips grow only with the logarithm
    of the keys. (Equal chunks of 1/8 of a worker's share left one worker idle
    for 5-7 % of a generation, waiting for the other's last task; a floor of
    24 episodes per task kept a racing round of 4 programs on one worker.)
    The cut depends only on the arguments, and every key's evaluation only on
    the key and the seeds, so results do not depend on how the chunks fall."""
    chunks: list[list[Hashable]] = []
    start = 0
    while start < len(keys):
        size = math.ceil((len(keys) - start) / (share * slots))
        chunks.append(list(keys[start : start + size]))
        start += size
    return chunks


def _init_child(parent: int, initializer: Callable[..., None], initargs: tuple[Any, ...]) -> None:
    die_with_parent(parent)  # first: a kill -9 of the parent must not leave the pool behind
    initializer(*initargs)


def _ready(_: int) -> None:
    """A no-op task: submitting one per worker starts them all."""


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored while worker processes are created: a spawned child inherits
    an ignored signal across exec and so never sees the terminal's Ctrl-C, while
    a handler would be reset. The window is only the process creation itself."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def start_workers(workers: int, initializer: Callable[..., None], initargs: tuple[Any, ...] = ()) -> ProcessPoolExecutor:
    """A process pool with all ``workers`` running. Spawned, not forked: the progress
    display runs a thread, and forking a threaded process can deadlock the child.
    Ctrl-C goes to the whole process group, and a worker still importing would die
    of it and break the pool: one no-op task per worker creates them all now, with
    SIGINT ignored from their first moment (``initializer`` should keep it so).
    Each worker exits when this process dies (``dogbot.lifeline``)."""
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_child, initargs=(os.getpid(), initializer, initargs))
    with _sigint_ignored():
        started = [pool.submit(_ready, i) for i in range(workers)]
    for future in started:
        future.result()
    return pool


def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def capped_workers(workers: int | None, echo: Callable[[str], Any]) -> int | None:
    """More processes than cores only add memory and switching; cap them and say so."""
    cores = default_workers()
    if workers is not None and workers > cores:
        echo(f"warning: {workers} workers asked for, this machine has {cores} cores; using {cores}")
        return cores
    return workers


class LocalPool:
    """Evaluates lists of distinct keys, in this process (1 worker) or in worker processes."""

    def __init__(self, experiment: Experiment, workers: int | None = None):
        self.experiment = experiment
        self.workers = workers or default_workers()
        self._pool: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            # A custom fitness travels by reference: a module-level function that the workers import.
            self._pool = start_workers(self.workers, _init_worker, (self.experiment.config.to_dict(), self.experiment.score))
        return self._pool

    def evaluate(
        self, keys: Sequence[Hashable], seeds: Sequence[int], experiment: Experiment | None = None
    ) -> list[Evaluation]:
        try:
            return self._evaluate(keys, seeds, experiment or self.experiment)
        except BrokenProcessPool:
            check_interrupt()  # a worker killed by the user's Ctrl-C: that is what happened
            raise DogbotError("an evaluation worker process died; resume the run to continue") from None

    def _evaluate(self, keys: Sequence[Hashable], seeds: Sequence[int], experiment: Experiment) -> list[Evaluation]:
        seeds = tuple(seeds)
        if self.workers == 1 or len(keys) < 2:
            return [evaluate_key(experiment, key, seeds) for key in keys]
        chunks = chunk_keys(keys, self.workers)
        # The workers hold the pool's own experiment; another one travels as its config.
        config_json = None if experiment is self.experiment else experiment.config.model_dump_json()
        results: list[Evaluation] = []
        for chunk_result in self._executor().map(_evaluate_chunk, chunks, [seeds] * len(chunks),
                                                 [config_json] * len(chunks)):
            check_interrupt()
            results.extend(chunk_result)
        return results

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> "LocalPool":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
