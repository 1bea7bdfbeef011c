"""Atomic file writes: a reader (or a resume after kill -9) sees the old file or the new one, never half.

Every file dogbot writes goes through here, so this is also the one place that
refuses dangerous targets and turns an ``OSError`` into a one-line error:

- only a regular file is ever replaced: a device node (``/dev/null``,
  ``/dev/full``), a directory, a FIFO or a symlink at the target path is
  refused, never swapped for a plain file;
- the new file is fsynced before the rename and its directory after it, so
  the rename itself survives a power cut;
- a folder that cannot be created or written (read-only, permission denied,
  disk full) raises ``OutputError`` naming the path and the reason.
"""

from __future__ import annotations

import json
import os
import stat
import tempfile
from pathlib import Path
from typing import Any

from dogbot.errors import OutputError


def output_error(error: OSError, path: str | Path) -> OutputError:
    """``OSError`` -> one line: the path it concerns and the reason (e.g. "Read-only file system")."""
    return OutputError(f"cannot write: {error.strerror or error}", source=path)


def make_dir(path: str | Path) -> Path:
    """``mkdir -p`` for an output folder, with ``OutputError`` instead of ``OSError``."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError("exists and is not a directory", source=path) from None
    except OSError as error:
        raise output_error(error, path) from None
    return path


def check_target(path: str | Path) -> Path:
    """Refuse a target that exists and is not a regular file (checked without following symlinks)."""
    path = Path(path)
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return path
    except OSError as error:
        raise output_error(error, path) from None
    if stat.S_ISLNK(mode):
        raise OutputError("is a symlink; not replacing it (write to its target instead)", source=path)
    if not stat.S_ISREG(mode):
        raise OutputError("exists and is not a regular file; not replacing it", source=path)
    return path


def write_bytes(path: str | Path, data: bytes) -> None:
    path = check_target(path)
    make_dir(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as error:
        # Name the file asked for, and the folder that would not take it: "/proc: cannot
        # write" alone hid which output it was (the folder is usually not what the user typed).
        reason = error.strerror or error
        raise OutputError(f"cannot create a file in {path.parent}: {reason}", source=path) from None
    try:
        # mkstemp makes the file private (0600); give it the mode a plain open() would.
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        check_target(path)  # again: something may have appeared there while we wrote
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    except BaseException as error:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(error, OSError):
            raise output_error(error, path) from None
        raise


def _fsync_dir(directory: Path) -> None:
    """Make the rename durable: the directory entry lives in the directory's own blocks."""
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> None:
    write_bytes(path, text.encode("utf-8"))


def write_json(path: str | Path, obj: Any) -> None:
    write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")
