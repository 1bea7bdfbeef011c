"""One line for every way out of a robot session, saying that the legs stopped.

The body has already halted when an exception gets here (the episode
runner's, or the caller's, ``finally``), and ``open_robot`` has released the
port; this layer turns what happened into the single line the user sees:
normal end, Ctrl-C (``Interrupted``, exit 130), or a hardware error with the
state of the legs appended; a normal end whose STOP could not be written is a
hardware error too.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from dogbot.errors import HardwareError, Interrupted


@contextmanager
def stop_report(port: str | None, echo: Callable[[str], None]) -> Iterator[list]:  # type: ignore[type-arg]
    """Turn every way out of a robot episode into one line that says the legs stopped.

    The runner has already halted the body (its ``finally``) when an exception
    reaches here, and the port is released by the ``open_robot`` block inside;
    ``bodies`` lets the block report a halt that could not be written."""
    bodies: list = []  # type: ignore[type-arg]
    where = f" on {port}" if port else ""

    def failed_halts() -> list[Exception]:
        return [b.halt_error for b in bodies if getattr(b, "halt_error", None) is not None]

    def safety() -> str:
        if not bodies:
            return ""  # the port never opened: nothing was sent, nothing to stop
        failed = failed_halts()
        if failed:
            return f"STOP could not be written ({failed[0]}); the boards stop on their own within 1 s"
        return "all legs STOP (0x00 strobed), port released" if port else "simulation stopped"

    try:
        yield bodies
    except KeyboardInterrupt:
        raise Interrupted(f"interrupted{where}" + (f": {safety()}" if safety() else "")) from None
    except HardwareError as error:
        if not safety():
            raise
        raise HardwareError(f"{error.message}; {safety()}", source=error.source, key=error.key) from None
    except Exception:
        # Anything else (a disk full, a broken pipe, a bug) goes on as it is, but a STOP
        # that never reached the legs must still be said, whatever the user sees next.
        if failed_halts():
            echo(safety())
        raise
    if failed_halts():
        # The episode ended, but its STOP never reached the legs: not a success (exit 1, not 0).
        raise HardwareError(f"the episode ended, but {safety()}", source=port)
    if port:
        echo(f"done{where}: {safety()}")
