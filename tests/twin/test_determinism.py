"""What the walker computes for its consumers never changes the walk, and the servo slew is the rule.

The walker skips work nobody asks for (the feet's contacts, the strokes, when no
frame callback listens); these tests hold that a walk watched frame by frame and
an unwatched one are the same walk to the last bit, and that the servo's
per-frame setpoints are exactly those of the documented per-step rule.
"""

from __future__ import annotations

import numpy as np

from dogbot.legtables import LEGS
from dogbot.twin.model import build_model
from dogbot.twin.servo import Servos
from dogbot.twin.settings import TwinSettings
from dogbot.twin.trace import Trace
from dogbot.twin.walker import Walker

SETTINGS = TwinSettings()
BEHAVIOURS = ("FORW", "LEFT", "LEFT", "BACK", "STOP", "RIGHT")


def _states(walker: Walker, seed: int) -> list[bytes]:
    walker.reset(seed)
    states = []
    for behaviour in BEHAVIOURS:
        walker.cycle(behaviour)
        states.append(walker.data.qpos.tobytes() + walker.data.qvel.tobytes())
    return states


def test_a_watched_walk_is_the_unwatched_walk_to_the_bit() -> None:
    model = build_model(SETTINGS)
    unwatched = Walker(model)
    watched = Walker(model)
    trace = Trace(watched)
    watched.on_frame = trace
    assert _states(watched, 5) == _states(unwatched, 5)
    assert trace.touching and any(t.any() for t in trace.touching) and not all(t.all() for t in trace.touching)


def test_the_frame_setpoints_follow_the_per_step_slew_rule() -> None:
    rng = np.random.default_rng(2)
    servos = Servos(SETTINGS, rng.normal(0.0, 0.02, (len(LEGS), 3)))
    reference = servos.setpoint.copy()
    limit = SETTINGS.servo.speed_rad_s * SETTINGS.timestep
    pulses = np.full((len(LEGS), 3), 125.0)
    for _ in range(30):
        # New pulses far (slew-limited) and near (reached within the frame), or the same again (held).
        if rng.random() < 0.7:
            pulses = pulses + np.rint(rng.normal(0.0, 8.0, pulses.shape))
        servos.command(pulses)
        expected = []
        for _ in range(10):
            reference = reference + np.clip(servos.target - reference, -limit, limit)
            expected.append(reference.copy())
        assert np.array_equal([setpoint.copy() for setpoint in servos.slew(10)], expected)
