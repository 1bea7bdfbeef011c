"""Ctrl-C (and SIGTERM, SIGHUP) at safe points only.

pymunk runs our contact callbacks inside cffi, which swallows an exception
raised there: a KeyboardInterrupt arriving mid-step would be lost and leave a
sensor's contact count wrong, silently. So while ``deferred_interrupts()`` is
active, SIGINT only sets a flag, and the code raises KeyboardInterrupt itself
at points where nothing is half done: between steps of an episode, between
evaluations, between generations, and on the hardware link between BUSY polls.

SIGTERM (``kill``, a service manager) and SIGHUP (a closed terminal or SSH
session) are handled the same way while it is active: without that, Python
would end without running any ``finally``, so a robot session would leave its
legs in their last stroke (the boards' watchdog stops them 1 s later) and an
evolution would lose the generation in progress. SIGTERM or SIGHUP that the
process was started to ignore (``nohup``) stays ignored. ``interruptible()`` lets
them through at once where the code waits on a person (a prompt).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Any

_requested = False


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    global _requested
    _requested = True


def check_interrupt() -> None:
    """Raise KeyboardInterrupt if Ctrl-C was pressed since the last check."""
    global _requested
    if _requested:
        _requested = False
        raise KeyboardInterrupt


DEFERRED = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
"""The signals deferred: SIGHUP does not exist on Windows."""


@contextmanager
def deferred_interrupts() -> Iterator[None]:
    """Defer SIGINT, SIGTERM and SIGHUP to the next ``check_interrupt()`` (main thread only;
    elsewhere a no-op)."""
    global _requested
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    # SIGTERM or SIGHUP the process was started to ignore (nohup) stays ignored: the user asked
    # for that. SIGINT is taken whatever came before: workers ignore it until they get here.
    previous: dict[int, Any] = {}
    try:
        _install(previous, _on_sigint, lambda signum: signum == signal.SIGINT or signal.getsignal(signum) is not signal.SIG_IGN)
        _requested = False
        yield
        check_interrupt()
    finally:
        _restore(previous)


def _install(previous: dict[int, Any], handler: Any, takes: Callable[[int], bool]) -> None:
    """Put ``handler`` on each deferred signal that ``takes``, noting the one before in
    ``previous`` first: a signal landing half way through must not leave a handler that
    no ``finally`` puts back (one raising at once inside a halt, or one deferring for good)."""
    for signum in DEFERRED:
        if takes(signum):
            previous[signum] = signal.getsignal(signum)
            signal.signal(signum, handler)


def _restore(previous: dict[int, Any]) -> None:
    for signum, handler in previous.items():
        signal.signal(signum, handler)


@contextmanager
def interruptible() -> Iterator[None]:
    """Inside ``deferred_interrupts()``: Ctrl-C, SIGTERM and SIGHUP raise at once (one already
    received, on entry), for code that waits on a person rather than on the simulator: a
    ``kill`` must not wait for someone to answer a prompt. A signal the process ignores stays ignored."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    check_interrupt()
    previous: dict[int, Any] = {}
    try:  # default_int_handler raises KeyboardInterrupt
        _install(previous, signal.default_int_handler, lambda signum: signum == signal.SIGINT or signal.getsignal(signum) is _on_sigint)
        yield
    finally:
        _restore(previous)


def ignore_interrupts() -> None:
    """For worker processes: the parent decides what Ctrl-C means."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
