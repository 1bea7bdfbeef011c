"""The files dogbot ships: leg firmware, example mazes and configs.

In a source checkout (and an editable install) they are the top-level
``firmware/``, ``mazes/`` and ``configs/`` folders; a wheel carries copies as
package data in ``dogbot/_shipped/`` (see setup.py), found here through
``importlib.resources``. ``dogbot evolve maze1`` names a shipped config, and
``dogbot init DIR`` copies the examples for a user to edit.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

from dogbot.atomic import write_bytes
from dogbot.errors import ConfigError

FOLDERS = ("firmware", "mazes", "configs")
EXAMPLES = ("configs", "mazes")  # what ``dogbot init`` copies; the firmware is not for editing


def shipped(folder: str) -> Path:
    """The installed copy of ``folder`` (one of FOLDERS), or the source checkout's."""
    packaged = importlib.resources.files("dogbot") / "_shipped" / folder
    if packaged.is_dir():
        return Path(str(packaged))  # a wheel installs into a plain directory
    return Path(__file__).resolve().parents[1] / folder


def shipped_configs() -> list[str]:
    """The shipped configs' names, e.g. ``maze1`` and ``paper/maze1``."""
    root = shipped("configs")
    return sorted(path.relative_to(root).with_suffix("").as_posix() for path in root.rglob("*.yaml"))


def _resolve(name: str | Path, folder: str, shipped_names: list[str], kind: str) -> Path:
    """A file path as given, or, when no such file exists and it is a relative name
    (``maze1``, ``maze1.yaml``, ``paper/maze1``), the shipped file of that name in ``folder``."""
    path = Path(name)
    if path.exists() or path.is_absolute():
        return path
    candidate = shipped(folder) / (path if path.suffix == ".yaml" else path.with_name(f"{path.name}.yaml"))
    if candidate.is_file():
        return candidate
    raise ConfigError(f"no such {kind} file, and no shipped {kind} of that name "
                      f"(shipped: {', '.join(shipped_names)})", source=name)


def resolve_config(name: str | Path) -> Path:
    """A config file, or the shipped config of that name (``maze1``, ``paper/maze1``)."""
    return _resolve(name, "configs", shipped_configs(), "config")


def resolve_maze(name: str | Path) -> Path:
    """A maze file, or the shipped maze of that name (``maze1``)."""
    return _resolve(name, "mazes", sorted(p.stem for p in shipped("mazes").glob("*.yaml")), "maze")


def init_examples(directory: str | Path) -> tuple[list[Path], list[Path]]:
    """Copy the example configs and mazes into ``directory``; files already there are kept.
    Returns (written, kept)."""
    directory = Path(directory)
    written, kept = [], []
    for folder in EXAMPLES:
        source = shipped(folder)
        for path in sorted(source.rglob("*.yaml")):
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
