"""The files dogbot ships: leg firmware, example mazes, configs, calibration data and
reference programs.

In a source checkout (and an editable install) they are the top-level
``firmware/``, ``mazes/``, ``configs/``, ``calibration/`` and ``programs/`` folders; a wheel carries copies as
package data in ``dogbot/_shipped/`` (see setup.py), found here through
``importlib.resources``. ``dogbot evolve maze1`` names a shipped config,
``dogbot replay maze1-wall-follower`` a shipped program, and
``dogbot init DIR`` copies the examples for a user to edit.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

from dogbot.atomic import write_bytes
from dogbot.errors import ConfigError

FOLDERS = ("firmware", "mazes", "configs", "calibration", "programs")
EXAMPLES = ("configs", "mazes", "calibration")  # what ``dogbot init`` copies; the firmware is not for editing


def shipped(folder: str) -> Path:
    """The installed copy of ``folder`` (one of FOLDERS), or the source checkout's."""
    packaged = importlib.resources.files("dogbot") / "_shipped" / folder
    if packaged.is_dir():
        return Path(str(packaged))  # a wheel installs into a plain directory
    return Path(__file__).resolve().parents[1] / folder


def shipped_names(folder: str) -> list[str]:
    """The names of the YAML files shipped in ``folder``, e.g. ``maze1`` and ``paper/maze1``."""
    root = shipped(folder)
    return sorted(path.relative_to(root).with_suffix("").as_posix() for path in root.rglob("*.yaml"))


# What a file of each named folder is, in an error's words, and its suffix.
_KINDS = {"configs": ("config", ".yaml"), "mazes": ("maze", ".yaml"), "programs": ("program", ".json")}


def _named(folder: str, name: str | Path) -> Path | None:
    """``name`` as given when such a file exists (or it is absolute), else the shipped
    file of that name in ``folder`` (the suffix may be left out), else None."""
    path = Path(name)
    if path.exists() or path.is_absolute():
        return path
    suffix = _KINDS[folder][1]
    candidate = shipped(folder) / (path if path.suffix == suffix else path.with_name(f"{path.name}{suffix}"))
    return candidate if candidate.is_file() else None


def resolve_shipped(folder: str, name: str | Path) -> Path:
    """A file path as given, or, when no such file exists and it is a relative name
    (``maze1``, ``maze1.yaml``, ``paper/maze1``), the file of that name shipped in
    ``folder`` (``configs`` or ``mazes``). Every command that takes a config or a
    maze resolves it here."""
    found = _named(folder, name)
    if found is None:
        kind = _KINDS[folder][0]
        raise ConfigError(f"no such {kind} file, and no shipped {kind} of that name "
                          f"(shipped: {', '.join(shipped_names(folder))})", source=name)
    return found


def resolve_config(name: str | Path) -> Path:
    return resolve_shipped("configs", name)


def resolve_maze(name: str | Path) -> Path:
    return resolve_shipped("mazes", name)


def installed(path: str | Path) -> bool:
    """Whether ``path`` lies in the installed package's shipped files (a wheel's site-packages),
    where nothing may be written (a checkout's own folders are the user's to write in)."""
    packaged = Path(str(importlib.resources.files("dogbot") / "_shipped"))
    return packaged.is_dir() and Path(path).resolve().is_relative_to(packaged.resolve())


def shipped_programs() -> list[str]:
    """The shipped reference programs' names, e.g. ``maze1-wall-follower``."""
    return sorted(path.stem for path in shipped("programs").glob("*.json"))


def resolve_program(name: str | Path) -> Path:
    """A program file path as given, or, when no such file exists and it is a relative
    name (``maze1-wall-follower``), the shipped program of that name; else the path
    as given, for the reader to report."""
    return _named("programs", name) or Path(name)


def init_examples(directory: str | Path) -> tuple[list[Path], list[Path]]:
    """Copy the example configs, mazes and calibration into ``directory``; files already there are kept.
    Returns (written, kept)."""
    directory = Path(directory)
    written, kept = [], []
    for folder in EXAMPLES:
        source = shipped(folder)
        for path in sorted(p for p in source.rglob("*") if p.is_file()):
            target = directory / folder / path.relative_to(source)
            if target.exists():
                kept.append(target)
                continue
            try:
                data = path.read_bytes()
            except OSError as error:
                raise ConfigError(f"cannot read the shipped file: {error.strerror}", source=path) from None
            write_bytes(target, data)
            written.append(target)
    return written, kept
