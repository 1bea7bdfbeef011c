"""Evaluations on a Dask distributed cluster: the same results as the local pool.

Each task gets the experiment's config (as JSON) and the maze files' bytes, so
a worker on another machine needs dogbot installed but not the maze files: it
writes the bytes to temporary files once per process, and ``Experiment``
checks them against the mazes' sha256. A maze family's mazes are generated
from the config itself (its ``maze.drawn``), so its tasks carry no files. Workers keep the built Experiment per
thread, keyed by a hash of config and maze, so a task does not rebuild it.

Tasks are pure (their result depends only on the keys, seeds and payload), so
Dask may run one again when a worker dies or when it raised: nothing is lost
and nothing changes.
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import importlib.metadata
import os
import platform
import shutil
import tempfile
import threading
import uuid
from collections import OrderedDict
from collections.abc import Hashable, Sequence
from concurrent.futures import CancelledError
from dataclasses import dataclass
from pathlib import Path

import numpy
import pymunk
from distributed import Future, as_completed
from distributed.scheduler import KilledWorker

import dogbot
from dogbot.config import ExperimentConfig
from dogbot.errors import DogbotError
from dogbot.evolve.backends import connect_scheduler
from dogbot.evolve.pool import chunk_keys
from dogbot.evolve.scoring import Evaluation, evaluate_key
from dogbot.experiment import Experiment
from dogbot.interrupt import check_interrupt
from dogbot.validation import read_bytes

TASK_RETRIES = 2  # for exceptions raised by a task; a lost worker is rescheduled by Dask itself
CACHED_EXPERIMENTS = 8  # per worker thread; a sweep may send several configs to one worker


@dataclass(frozen=True)
class Payload:
    """What a worker needs to rebuild the experiment: config, and each maze file's hash and bytes."""

    config_json: str
    mazes: tuple[tuple[str, bytes], ...]  # (sha256, bytes) per maze file, in the config's order
    digest: str  # sha256 over config and mazes: the worker's cache key
    code: str  # the client's code_fingerprint(): a worker must run the same code

    @classmethod
    def of(cls, experiment: Experiment) -> "Payload":
        mazes = []
        if experiment.config.family is None:
            for maze in experiment.mazes:
                maze_bytes = read_bytes(maze.source)
                sha = hashlib.sha256(maze_bytes).hexdigest()
                if maze.sha256 and sha != maze.sha256:
                    # The workers would score a different maze than this process loaded.
                    raise DogbotError("the maze file has changed since the experiment loaded it", source=maze.source)
                mazes.append((sha, maze_bytes))
        config_json = experiment.config.model_dump_json()
        digest = hashlib.sha256(config_json.encode() + b"".join(b"\0" + data for _, data in mazes)).hexdigest()
        return cls(config_json, tuple(mazes), digest, code_fingerprint())


@functools.cache
def code_fingerprint() -> str:
    """A hash of dogbot's source and of the versions that decide an episode's numbers.
    A worker with other code would score programs differently without any error."""
    package = Path(dogbot.__file__).parent
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    for version in (platform.python_version(), numpy.__version__, pymunk.version, importlib.metadata.version("deap")):
        digest.update(version.encode() + b"\0")
    return digest.hexdigest()


# -- the worker side ---------------------------------------------------------
_maze_dir: str | None = None
_maze_lock = threading.Lock()
_thread_cache = threading.local()


def _maze_file(sha256: str, maze_bytes: bytes) -> str:
    """A payload's maze as a file in this process's temp folder, written once.
    Written to a side name and renamed, so a retried or concurrent task never reads half a file."""
    global _maze_dir
    with _maze_lock:
        if _maze_dir is None:
            _maze_dir = tempfile.mkdtemp(prefix="dogbot-mazes-")
            atexit.register(shutil.rmtree, _maze_dir, True)
        path = os.path.join(_maze_dir, f"{sha256}.yaml")
        if not os.path.exists(path):
            side = f"{path}.{threading.get_ident()}.part"
            with open(side, "wb") as handle:
                handle.write(maze_bytes)
            os.replace(side, path)
    return path


def worker_experiment(payload: Payload) -> Experiment:
    """The payload's Experiment, built once per thread: an Experiment reuses one
    simulator across episodes, so two threads must never share one."""
    cache: OrderedDict[str, Experiment] | None = getattr(_thread_cache, "experiments", None)
    if cache is None:
        cache = _thread_cache.experiments = OrderedDict()
    experiment = cache.get(payload.digest)
    if experiment is None:
        config = ExperimentConfig.model_validate_json(payload.config_json)
        if payload.mazes:
            # maze_sha256 makes Experiment.from_config check the bytes it loads.
            files = [_maze_file(sha, data) for sha, data in payload.mazes]
            config = config.with_mazes(files, [sha for sha, _ in payload.mazes])
        experiment = cache[payload.digest] = Experiment.from_config(config)
        while len(cache) > CACHED_EXPERIMENTS:
            cache.popitem(last=False)
    cache.move_to_end(payload.digest)
    return experiment


def evaluate_chunk(payload: Payload, keys: list[Hashable], seeds: tuple[int, ...]) -> list[Evaluation]:
    """One task: evaluate ``keys`` on ``seeds``. Pure, so safe to run again."""
    if payload.code != code_fingerprint():
        raise DogbotError(
            f"worker {platform.node()} runs other dogbot code or library versions than the client "
            f"(fingerprint {code_fingerprint()[:12]} vs {payload.code[:12]}): install the same commit everywhere"
        )
    experiment = worker_experiment(payload)
    return [evaluate_key(experiment, key, seeds) for key in keys]


# -- the client side ---------------------------------------------------------
class DaskPool:
    """Evaluates lists of distinct keys on the Dask scheduler at ``address``.

    Connects (and waits for at least one worker) at construction, so a wrong
    address fails before generation 0, as one DogbotError after ``timeout`` seconds.
    """

    def __init__(self, experiment: Experiment, address: str, timeout: float = 10.0):
        self.experiment = experiment
        self.address = address
        self._payload = Payload.of(experiment)
        self._client = connect_scheduler(address, timeout)

    def _payload_for(self, experiment: Experiment | None) -> Payload:
        if experiment is None or experiment is self.experiment:
            return self._payload
        return Payload.of(experiment)  # a maze family's generation: its config alone

    def threads(self) -> int:
        """Worker threads in the cluster now (it may grow or shrink between generations)."""
        return max(1, sum(self._client.nthreads().values()))

    def evaluate(
        self, keys: Sequence[Hashable], seeds: Sequence[int], experiment: Experiment | None = None
    ) -> list[Evaluation]:
        seeds = tuple(seeds)
        if not keys:
            return []
        payload = self._payload_for(experiment)
        chunks = chunk_keys(keys, self.threads())
        # The payload goes inline with every task (a few kB): data scattered to
        # one worker would die with it, and the tasks that need it would fail.
        # Unique keys, because a key cancelled here could otherwise cancel an equal
        # task of the next call before the scheduler has forgotten it.
        batch = uuid.uuid4().hex
        futures: list[Future] = [
            self._client.submit(
                evaluate_chunk, payload, chunk, seeds, key=f"dogbot-evaluate-{batch}-{i}", retries=TASK_RETRIES
            )
            for i, chunk in enumerate(chunks)
        ]
        try:
            for future in as_completed(futures, loop=self._client.loop):
                check_interrupt()  # Ctrl-C stops between chunks, as with the local pool
                if future.status != "finished":
                    future.result()  # raise a failed chunk's error now, not after the rest
            results: list[Evaluation] = []
            for chunk_result in self._client.gather(futures):
                results.extend(chunk_result)
            return results
        except CancelledError:
            # What the client raises for every pending task once the scheduler is gone;
            # there is nothing left to cancel.
            raise DogbotError(
                "lost the Dask scheduler in the middle of a generation (finished generations are checkpointed)",
                source=self.address,
            ) from None
        except BaseException as error:
            self._client.cancel(futures)  # Ctrl-C or a failed chunk: stop the rest of the generation
            if isinstance(error, KilledWorker):
                raise DogbotError(f"a task killed several workers in a row, giving up ({error})", source=self.address) from None
            raise

    def close(self) -> None:
        self._client.close()

    def __enter__(self) -> "DaskPool":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
