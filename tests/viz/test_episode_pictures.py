"""best-path.png and the replay GIF on what their artists say: the legend of the marks, each frame's reading."""

from __future__ import annotations

from pathlib import Path

import pytest
from matplotlib.colors import to_hex

from dogbot.config import ExperimentConfig
from dogbot.episode.runner import EpisodeResult
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.primitives import make_pset
from dogbot.gp.tokens import from_tokens
from dogbot.viz.draw import CONTACT_LABEL, PATH_LABEL, SENSOR_COLOUR, TOUCH_COLOUR, new_figure
from dogbot.viz.episode import episode_frames
from dogbot.viz.run import draw_path
from dogbot.vocabulary import SENSORS

MAZE2 = Path(__file__).resolve().parents[2] / "mazes" / "maze2.yaml"
LEFT_ON_CONTACT = ["IF_OR", "SL", "SR", "LEFT", "IF_NOT", "TS1", "FORW", "LEFT"]


@pytest.fixture(scope="module")
def experiment() -> Experiment:
    return Experiment.from_config(ExperimentConfig.model_validate({"maze": str(MAZE2)}))


def episode(experiment: Experiment, tokens: list[str]) -> EpisodeResult:
    key = behaviour_key(from_tokens(tokens, make_pset("strict"), 17, "test program"), "strict")
    return experiment.run(controller_for(key), 3)


@pytest.fixture(scope="module")
def walk(experiment: Experiment) -> EpisodeResult:
    result = episode(experiment, LEFT_ON_CONTACT)
    assert result.stop_reason == "goal" and any(any(s.after.sensors) for s in result.trajectory)
    return result


def legend(ax) -> dict[str, str]:  # type: ignore[no-untyped-def]
    """Legend text -> the colour of its mark."""
    box = ax.get_legend()
    return {t.get_text(): to_hex(h.get_color()) for t, h in zip(box.get_texts(), box.legend_handles)}


def test_the_path_picture_says_what_the_red_dots_are(experiment: Experiment, walk: EpisodeResult) -> None:
    _, ax = new_figure()
    draw_path(ax, experiment.maze, walk)
    assert legend(ax) == {PATH_LABEL: "#1f5fbf", CONTACT_LABEL: TOUCH_COLOUR}


def test_no_contact_no_legend_entry_for_it(experiment: Experiment) -> None:
    untouched = episode(experiment, ["FORW"])
    untouched.trajectory = untouched.trajectory[:2]  # its first steps, in free space
    assert not any(untouched.start.sensors) and not any(any(s.after.sensors) for s in untouched.trajectory)
    _, ax = new_figure()
    draw_path(ax, experiment.maze, untouched)
    assert list(legend(ax)) == [PATH_LABEL]


def reading(ax) -> tuple[dict[str, str], list[str]]:  # type: ignore[no-untyped-def]
    """The frame's sensor names with their colours, and its other texts above the axes."""
    sensors = {t.get_text(): to_hex(t.get_color()) for t in ax.texts if t.get_text() in SENSORS}
    return sensors, [t.get_text() for t in ax.texts if t.get_text() not in SENSORS]


def test_each_gif_frame_shows_the_six_sensors_and_the_action_chosen_from_them(experiment: Experiment,
                                                                            walk: EpisodeResult) -> None:
    _, ax = new_figure()
    frames, draw = episode_frames(ax, experiment.maze, walk)
    assert frames == walk.time + 1
    touching = next(i for i, step in enumerate(walk.trajectory) if any(step.sensors_before))
    for i in (0, touching):
        draw(i)
        step = walk.trajectory[i]
        sensors, others = reading(ax)
        assert sensors == {name: TOUCH_COLOUR if on else SENSOR_COLOUR for name, on in zip(SENSORS, step.sensors_before)}
        assert f"action {step.action}" in others
        assert len(ax.texts) == len(SENSORS) + 2  # the last frame's reading was removed
    draw(frames - 1)
    assert "action end (goal)" in reading(ax)[1]
    assert CONTACT_LABEL in legend(ax)
