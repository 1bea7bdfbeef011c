"""Domain errors. The CLI turns each into one line: ``Error: <file>: <key path>: <what>``."""

from __future__ import annotations

from pathlib import Path


class DogbotError(Exception):
    """A user-facing error: bad input, missing hardware, a failed link.

    ``source`` is the file (or device) the problem is in, ``key`` the dotted key
    path inside it; either may be omitted when it does not apply.
    """

    def __init__(self, message: str, *, source: str | Path | None = None, key: str | None = None):
        self.message = message
        self.source = str(source) if source is not None else None
        self.key = key
        super().__init__(str(self))

    def __str__(self) -> str:
        parts = [p for p in (self.source, self.key) if p]
        parts.append(self.message)
        return ": ".join(parts)


class ConfigError(DogbotError):
    """A config, maze or program file that does not validate."""


class HardwareError(DogbotError):
    """The link to the robot or a board failed. The host has tried to stop the legs; the
    message says whether the STOP could be written (``dogbot.hardware.safety``)."""


class UsageError(DogbotError):
    """A malformed command-line argument the library found (click's exit code 2)."""

    exit_code = 2


class OutputError(DogbotError):
    """A file or folder could not be written (read-only, no permission, disk full, not a regular file)."""


class Interrupted(DogbotError):
    """Ctrl-C: what was running stopped safely (a run's checkpoint is saved, the legs are stopped)."""

    exit_code = 130
