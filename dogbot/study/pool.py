"""Local worker processes that each run whole runs, one after another.

Our own processes rather than a ProcessPoolExecutor because the parent needs
their pids (to pass Ctrl-C on when it alone got the signal) and a channel for
per-generation progress. Each worker defers SIGINT to safe points like
``dogbot evolve`` does, so an interrupted run loses at most the generation in
progress, and it dies with the parent (``dogbot.lifeline``): a sweep killed
with SIGKILL leaves no orphan still writing into run folders that a restarted
sweep resumes.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import signal
import traceback
from collections.abc import Iterator, Sequence
from typing import Any

from dogbot.errors import DogbotError
from dogbot.interrupt import check_interrupt, deferred_interrupts
from dogbot.lifeline import die_with_parent
from dogbot.study.runs import RunSpec, run_one

Message = tuple[str, int, Any]  # (kind, index into the task list, payload)
POLL_S = 0.2


def _worker(tasks: Any, results: Any, stop: Any, specs: Sequence[RunSpec], parent: int) -> None:
    die_with_parent(parent)
    # The worker starts with SIGINT ignored (see LocalPool.__enter__); from here on it
    # is deferred. A Ctrl-C that came before is still seen: the parent sets ``stop`` too.
    with deferred_interrupts():
        while True:
            if stop.is_set():
                return
            index = tasks.get()
            if index is None:
                return
            try:
                check_interrupt()  # a Ctrl-C between runs: take no new one
                results.put(("start", index, None))

                def progress(state: Any, index: int = index) -> None:
                    results.put(("generation", index, state.log[-1]["generation"]))

                outcome = run_one(specs[index], progress)
                results.put(("done", index, outcome.to_json()))
            except KeyboardInterrupt:
                results.put(("stopped", index, None))
                return
            except DogbotError as error:  # this run's problem: go on with the others
                results.put(("error", index, str(error)))
            except Exception:  # noqa: BLE001 - reported with the run's name at the end
                results.put(("error", index, traceback.format_exc().rstrip()))


class LocalPool:
    """``workers`` processes working through ``specs``; iterate to receive their messages."""

    def __init__(self, specs: Sequence[RunSpec], workers: int):
        context = multiprocessing.get_context("spawn")  # no fork of a process with a progress thread
        self.tasks = context.Queue()
        self.results = context.Queue()
        self.stop_event = context.Event()
        for index in range(len(specs)):
            self.tasks.put(index)
        self.workers = [
            context.Process(target=_worker, args=(self.tasks, self.results, self.stop_event, list(specs), os.getpid()), daemon=False)
            for _ in range(max(1, min(workers, len(specs))))
        ]
        for _ in self.workers:
            self.tasks.put(None)

    def __enter__(self) -> "LocalPool":
        # A child inherits an ignored SIGINT across exec, and Python then leaves it
        # ignored: a Ctrl-C while a worker is still importing cannot kill it with
        # a traceback. Each worker defers SIGINT itself once it is ready.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            for process in self.workers:
                process.start()
        finally:
            signal.signal(signal.SIGINT, previous)
        return self

    def messages(self) -> Iterator[Message]:
        """Messages until every worker has exited; checks for Ctrl-C between them."""
        while True:
            check_interrupt()
            try:
                yield self.results.get(timeout=POLL_S)
                continue
            except queue.Empty:
                pass
            if not any(p.is_alive() for p in self.workers):
                # A worker's last messages can still be in the pipe after it exited.
                yield from self._drain()
                return

    def _drain(self) -> Iterator[Message]:
        while True:
            try:
                yield self.results.get(timeout=POLL_S)
            except queue.Empty:
                return

    def crashed(self) -> list[int]:
        """Exit codes of workers that died without saying why (killed, out of memory)."""
        return [p.exitcode for p in self.workers if p.exitcode not in (0, None)]

    def stop(self) -> list[Message]:
        """Pass Ctrl-C on to the workers and wait for them to checkpoint and exit."""
        self.stop_event.set()
        for process in self.workers:
            if process.is_alive() and process.pid is not None:
                try:
                    os.kill(process.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        left: list[Message] = []
        while any(p.is_alive() for p in self.workers):
            left.extend(self._drain())
        left.extend(self._drain())
        return left

    def __exit__(self, *exc: object) -> None:
        for process in self.workers:
            process.join(timeout=5)
            if process.is_alive():
                process.kill()
                process.join()
        self.tasks.close()
        self.results.close()
