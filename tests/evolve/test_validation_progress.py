"""The end-of-run validation is seen while it runs, and counted in the time the summary gives."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from click.testing import CliRunner
from rich.console import Console

from dogbot.cli import main
from dogbot.config import ExperimentConfig
from dogbot.evolve.run_view import ProgressReporter
from dogbot.evolve.validation import validate_all
from dogbot.experiment import Experiment

from .conftest import REPO

FORWARD = ("table", ("FORW",) * 64)
LEFT = ("table", ("LEFT",) * 64)


@pytest.mark.parametrize("workers", [1, 2])
def test_validate_all_tells_its_progress_from_none_to_all(workers: int) -> None:
    experiment = Experiment.from_config(ExperimentConfig(maze=str(REPO / "mazes" / "maze2.yaml")))
    told: list[tuple[int, int]] = []
    validate_all([experiment], [FORWARD, LEFT], 3, workers=workers, progress=lambda *a: told.append(a))
    assert told[0] == (0, 6) and told[-1] == (6, 6)
    assert all(a[0] <= b[0] and a[1] == 6 for a, b in zip(told, told[1:]))
    assert len(told) >= 3  # not only the start and the end


def test_piped_validation_prints_plain_lines_at_the_quarters() -> None:
    lines: list[str] = []
    console = Console(file=io.StringIO())  # not a terminal
    with ProgressReporter(3, 0, console=console, echo=lines.append) as reporter:
        for done in (0, 10, 25, 40, 100):
            reporter.validating(done, 100)
    assert lines[0] == "validating the best program and the hall of fame: 100 fresh episodes"
    assert [line.split()[1] for line in lines[1:]] == ["25/100", "100/100"]  # 10 and 40 cross no new quarter


def test_validation_has_its_own_bar_on_a_terminal() -> None:
    console = Console(file=io.StringIO(), force_terminal=True, width=120, record=True)
    lines: list[str] = []
    with ProgressReporter(3, 0, console=console, echo=lines.append) as reporter:
        reporter.validating(0, 50)
        reporter.validating(50, 50)
    assert not lines
    shown = console.export_text()
    assert "gen -/3" in shown and "validate" in shown and "50/50 episodes" in shown


def test_evolve_shows_the_validation_and_counts_it_in_the_time(small_config: Path, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["evolve", str(small_config), "--out", str(tmp_path / "run"),
                                       "--generations", "0", "--workers", "1"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    start = lines.index(next(line for line in lines if line.startswith("validating the best program")))
    assert lines[start - 1].startswith("gen 0/0") and lines[start + 1].startswith("validate ")
    timing = next(line for line in lines if "episodes evaluated" in line)
    evolving, validating, wall = (float(part.rsplit(" ", 2)[-2]) for part in timing.split("; "))
    assert validating > 0 and wall >= evolving + validating
