"""Worker processes that die with the process that started them.

A ``kill -9`` of ``dogbot evolve`` or ``dogbot sweep`` gives its workers no
chance to be told. Left alone they would wait forever on their task queue
(each spawned worker holds both ends of its queue's pipe, so it never reads
end-of-file), and they hold the multiprocessing resource tracker's pipe open,
so the tracker lingers too; a sweep's worker would even go on writing into a
run folder that a restarted sweep resumes. ``die_with_parent`` is called first
thing in every worker: once the workers are gone the tracker sees its pipe
close and exits on its own.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
WATCH_INTERVAL_S = 0.5
"""How often the fallback watchdog looks at its parent."""


def die_with_parent(parent: int) -> None:
    """End this process when ``parent`` (the pid of the process that started it) exits.

    On Linux the kernel sends SIGKILL at the parent's death (``PR_SET_PDEATHSIG``).
    That only covers deaths from now on, so a parent that died while this process
    was starting is caught by comparing ``os.getppid()`` afterwards: an orphan has
    been handed to init or a subreaper. Elsewhere, or if ``prctl`` is unavailable,
    a daemon thread makes that comparison every WATCH_INTERVAL_S seconds.
    (The kernel ties the signal to the parent's *thread* that created the child:
    pools are started from the parent's main thread, which lives as long as it.)"""
    if not _kill_at_parent_death():
        threading.Thread(target=_watch, args=(parent,), name="lifeline", daemon=True).start()
    _exit_if_orphaned(parent)


def _kill_at_parent_death() -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent: int) -> None:
    while True:
        _exit_if_orphaned(parent)
        time.sleep(WATCH_INTERVAL_S)


def _exit_if_orphaned(parent: int) -> None:
    if os.getppid() != parent:
        os._exit(1)  # nobody is left to report to; skip cleanup that could block
