"""The twin walks: each behaviour's sign and stability, determinism for a seed, the missing extra."""

from __future__ import annotations

import math
import sys

import pytest

from dogbot.errors import DogbotError
from dogbot.twin.gaits import measure
from dogbot.twin.model import build_model
from dogbot.twin.settings import TwinSettings
from dogbot.twin.walker import Walker

DEFAULT = TwinSettings()
PERTURBED = TwinSettings.model_validate({"servo": {"deg_per_unit": 0.36}, "friction": 0.5})


@pytest.mark.parametrize("settings", [DEFAULT, PERTURBED], ids=["default", "dpu0.36-friction0.5"])
def test_each_behaviour_does_what_it_is_named_for(settings: TwinSettings) -> None:
    """The issue's targets, on a cut-down run (5 cycles, 2 seeds): FORW forward, BACK
    backward, LEFT and RIGHT turning in place, upright, feet clear of the floor."""
    gaits = {name: gait.summary() for name, gait in measure(settings, cycles=5, seeds=2).items()}
    assert gaits["FORW"]["dx"] >= 5.0
    assert gaits["BACK"]["dx"] <= -3.0
    assert gaits["LEFT"]["dyaw"] >= 0.15
    assert gaits["RIGHT"]["dyaw"] <= -0.15
    for name in ("LEFT", "RIGHT"):
        assert abs(gaits[name]["dx"]) <= 3.0, name
    for name, g in gaits.items():
        assert g["falls"] == 0, name
        assert max(g["max_roll_deg"], g["max_pitch_deg"]) <= 20.0, name
        assert g["drag"] <= (0.05 if settings is DEFAULT else 0.12), name


def test_the_feet_reach_is_measured_in_the_trunks_frame() -> None:
    """Walking or turning, the farthest foot stands about where the geometry puts it at the
    stand pose (the trot's roll adds a little), and it moves in with the hips. A reach read
    in the world frame would grow as LEFT turns the robot towards 45 deg."""
    spread = TwinSettings.model_validate({"leg": {"hip_y": DEFAULT.leg.hip_y + 5.0}})
    shipped = measure(DEFAULT, behaviours=("FORW", "LEFT"), cycles=3, seeds=1)
    wide = measure(spread, behaviours=("FORW", "LEFT"), cycles=3, seeds=1)
    leg = DEFAULT.leg
    reach = leg.coxa + leg.femur * math.cos(math.radians(leg.femur_rise)) + leg.foot_radius
    for name in ("FORW", "LEFT"):
        assert leg.hip_y + reach - 1.0 <= shipped[name].side_reach_cm <= leg.hip_y + reach + 3.0, name
        assert wide[name].side_reach_cm - shipped[name].side_reach_cm == pytest.approx(5.0, abs=1.0), name
        assert leg.hip_x < shipped[name].front_reach_cm < leg.hip_x + reach, name


def _walk(seed: int) -> list[tuple[float, float, float]]:
    walker = Walker(build_model(DEFAULT))
    walker.reset(seed)
    poses = []
    for behaviour in ("FORW", "LEFT", "BACK"):
        walker.cycle(behaviour)
        poses.append(walker.pose())
    return poses


def test_an_episode_is_reproducible_for_a_seed() -> None:
    assert _walk(3) == _walk(3)
    assert _walk(3) != _walk(4)  # the seed draws the servo offsets and foot friction


def test_a_behaviour_change_strobes_one_resync_stop() -> None:
    walker = Walker(build_model(DEFAULT))
    phases: list[tuple[int, ...]] = []
    play = walker.phase
    walker.phase = lambda codes: (phases.append(codes), play(codes))  # type: ignore[method-assign]
    walker.reset(1)
    walker.cycle("FORW")
    walker.cycle("FORW")
    walker.cycle("LEFT")
    from dogbot.legtables import PHASE_TABLE

    stop = (0, 0, 0, 0)
    assert phases == [*PHASE_TABLE["FORW"], *PHASE_TABLE["FORW"], stop, *PHASE_TABLE["LEFT"]]


def test_without_mujoco_one_line_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError
    with pytest.raises(DogbotError) as caught:
        build_model(DEFAULT)
    assert "'twin' extra" in str(caught.value) and "dogbot[twin]" in str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_phase_is_its_longest_stroke_and_one_idle_frame() -> None:
    """The host strobes the next word in the first frame it sees BUSY low, and the boards
    take it up at the next frame start (firmware/legs.s, hardware/link.py): one idle frame
    between phases, not two. A FORW cycle is then 2 x (19 + 1) frames of 20 ms, 0.8 s."""
    walker = Walker(build_model(DEFAULT))
    busy: list[bool] = []
    walker.reset(2)
    walker.on_frame = lambda record: busy.append(any(stroke is not None for stroke in record.strokes))
    start = walker.time
    walker.cycle("FORW")
    walker.cycle("FORW")
    assert busy == ([True] * 19 + [False]) * 4
    assert walker.time - start == pytest.approx(1.6)
