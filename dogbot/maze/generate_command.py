"""``dogbot maze generate``: one generated maze to a file (or stdout), or a numbered set to a folder."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from dogbot.atomic import write_text
from dogbot.errors import UsageError
from dogbot.maze.generate import MazeParameters, generate, maze_name

MAX_COUNT = 10_000


def generate_command(parameters: MazeParameters, *, count: int | None = None, out: str | Path | None = None) -> list[Path] | str:
    """Seeds ``parameters.seed`` and on, ``count`` of them, as ``<out>/<name>.yaml``; or, with
    no ``count``, the one maze to ``out`` (a file), or its text when there is no ``out``."""
    for option, problem in parameters.problems():
        raise UsageError(problem, source=f"--{option.replace('_', '-')}")
    if count is None:
        text = generate(parameters).yaml()
        if out is None:
            return text
        write_text(out, text)
        return [Path(out)]
    if out is None:
        raise UsageError("--count needs --out DIR, the folder for the mazes", source="--count")
    if not 1 <= count <= MAX_COUNT:
        raise UsageError(f"must be 1 to {MAX_COUNT}, got {count}", source="--count")
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise UsageError("with --count, --out names a folder, and this is a file", source=folder)
    written = []
    for seed in range(parameters.seed, parameters.seed + count):
        one = replace(parameters, seed=seed)
        path = folder / f"{maze_name(one)}.yaml"
        write_text(path, generate(one).yaml())
        written.append(path)
    return written
