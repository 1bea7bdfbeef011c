"""Build hook: a wheel carries the project's top-level ``firmware/``, ``mazes/``, ``configs/``,
``calibration/`` and ``programs/``.

Those folders stay where the project keeps them; ``build_py`` copies every file
in them (by glob, so new firmware sources and images need no change here) to
``dogbot/_shipped/<folder>/`` in the wheel, where ``dogbot.resources`` finds
them through ``importlib.resources``. An editable install reads the source
folders directly, so nothing is copied for it. Everything else is in
pyproject.toml.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

SHIPPED = ("firmware", "mazes", "configs", "calibration", "programs")
SKIPPED = {"obj", "__pycache__"}  # scratch folders, never data


def shipped_files(root: Path) -> list[Path]:
    """Every file under the shipped folders, relative to ``root``."""
    files = []
    for folder in SHIPPED:
        for path in sorted((root / folder).rglob("*")):
            relative = path.relative_to(root)
            if path.is_file() and not SKIPPED & set(relative.parts):
                files.append(relative)
    return files


def copy_shipped(root: Path, target: Path) -> list[Path]:
    """Copy the shipped folders from the source tree ``root`` into ``target``; return the files written."""
    written = []
    for relative in shipped_files(root):
        destination = target / relative
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(root / relative, destination)
        written.append(destination)
    return written


class BuildWithShippedData(build_py):
    def run(self) -> None:
        super().run()
        if not getattr(self, "editable_mode", False):
            copy_shipped(Path(__file__).resolve().parent, Path(self.build_lib) / "dogbot" / "_shipped")


if __name__ == "__main__":
    setup(cmdclass={"build_py": BuildWithShippedData})
