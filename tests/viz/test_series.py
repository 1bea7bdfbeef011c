"""The pictures by generation on what they really draw: a run solved in generation 0 has one point."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.lines import Line2D

from dogbot.viz.draw import new_figure
from dogbot.viz.run import draw_fitness
from dogbot.viz.study import draw_quartiles, draw_success


def log_rows(*best: float) -> list[dict[str, float]]:
    return [{"generation": g, "best": b, "mean": b - 10, "median": b - 5} for g, b in enumerate(best)]


def marked(line: Line2D) -> bool:
    return line.get_marker() not in (None, "", " ", "None")


def shows_something(line: Line2D) -> bool:
    """A line matplotlib really draws: a segment of some length, or a mark."""
    xs = np.asarray(line.get_xdata(), dtype=float)
    return len(xs) > 0 and (np.ptp(xs) > 0 or marked(line))


def visible_ticks(ax: Axes) -> list[float]:
    low, high = ax.get_xlim()
    return [t for t in ax.get_xticks() if low <= t <= high]


def legend_texts(ax: Axes) -> list[str]:
    legend = ax.get_legend()
    return [t.get_text() for t in legend.get_texts()] if legend is not None else []


def test_a_run_solved_in_generation_0_draws_a_point_and_a_marked_line() -> None:
    _, ax = new_figure()
    draw_fitness(ax, log_rows(77983.0))
    lines = {line.get_label(): line for line in ax.lines}
    assert set(lines) == {"best", "mean", "median"}
    for label, value in (("best", 77983.0), ("mean", 77973.0), ("median", 77978.0)):
        line = lines[label]
        assert list(line.get_xdata()) == [-0.5, 0.0, 0.5]  # a level line across generation 0's width
        assert list(line.get_ydata()) == [value] * 3
        assert marked(line) and line.get_markevery() == [1]  # the mark on generation 0 itself
    low, high = ax.get_xlim()
    assert low <= -0.5 and high >= 0.5  # not the -0.04..0.04 of a lone point
    assert visible_ticks(ax) == [0.0]
    assert legend_texts(ax) == ["best", "mean", "median"]
    assert all(marked(handle) for handle in ax.get_legend().legend_handles)  # the legend shows the mark drawn


def test_longer_runs_are_drawn_as_they_are_and_tick_at_whole_generations() -> None:
    _, ax = new_figure()
    draw_fitness(ax, log_rows(1.0, 5.0, 3.0))
    best = next(line for line in ax.lines if line.get_label() == "best")
    assert list(best.get_xdata()) == [0.0, 1.0, 2.0] and list(best.get_ydata()) == [1.0, 5.0, 3.0]
    assert not marked(best)
    ticks = visible_ticks(ax)
    assert ticks and all(float(t).is_integer() for t in ticks), ticks
    assert set(ticks) >= {0.0, 1.0, 2.0}


def test_the_success_legend_names_only_the_curves_drawn_and_each_is_drawn() -> None:
    _, ax = new_figure()
    draw_success(ax, {"maze1 (2 runs)": [0.5, 0.5, 1.0], "maze2 (2 runs)": [1.0], "maze3 (0 runs)": []})
    drawn = [line.get_label() for line in ax.lines if shows_something(line)]
    assert drawn == ["maze1 (2 runs)", "maze2 (2 runs)"]
    assert legend_texts(ax) == drawn
    maze2 = ax.lines[1]
    assert list(maze2.get_ydata()) == [1.0] * 3 and marked(maze2)
    assert all(float(t).is_integer() for t in visible_ticks(ax))


def test_one_generation_of_quartiles_is_a_band_with_width_and_a_marked_median() -> None:
    _, ax = new_figure()
    draw_quartiles(ax, [[10.0, 20.0, 30.0]])
    (band,) = ax.collections
    extent = band.get_datalim(ax.transData)
    assert extent.width == pytest.approx(1.0) and extent.y0 == pytest.approx(15.0) and extent.y1 == pytest.approx(25.0)
    (median,) = ax.lines
    assert list(median.get_ydata()) == [20.0] * 3 and marked(median)
    assert legend_texts(ax) == ["quartiles", "median"]
    assert visible_ticks(ax) == [0.0]


def test_the_report_of_runs_solved_in_generation_0_draws_their_curves(tmp_path, monkeypatch) -> None:
    """``dogbot report`` on a sweep whose runs all stopped in generation 0: one point per curve."""
    from dogbot.study.report import build_report
    from dogbot.viz import study
    from tests.study.test_report import write_run

    for seed in (0, 1):
        write_run(tmp_path / "runs" / "maze2" / f"seed-{seed}", name="maze2", seed=seed, solved_at=0)
    figures = []
    real = study.save_png

    def keep(figure, out):  # type: ignore[no-untyped-def]
        figures.append(figure)
        return real(figure, out)

    monkeypatch.setattr(study, "save_png", keep)
    build_report([str(tmp_path / "runs")], tmp_path / "report.md", warn=lambda line: None)
    (success_ax,), (fitness_ax,) = (f.axes for f in figures)
    drawn = [line.get_label() for line in success_ax.lines if shows_something(line)]
    assert drawn == legend_texts(success_ax) == ["maze2 (2 runs)"]
    assert [line.get_label() for line in fitness_ax.lines if shows_something(line)] == ["median"]
