"""The episode's robot: its gait means, drawn from the episode's seed.

Two draws, each from a generator of its own (so the simulator's cycle noise is
unchanged), and each depending only on the episode seed, hence the same in
evolution, validation and replay, for any number of workers:

- The build: robots built to one design differ in their mean step and turn
  (servo offsets, foot friction; the MuJoCo twin's robots, docs/twin.md). Each
  behaviour's ``build_step_sd`` and ``build_turn_sd`` give the spread; the
  episode's robot adds an offset drawn from the gait's distribution. A program
  that needs the drift of the mean robot then fails, as it does on the twin's
  robots that drift less.
- The envelope (``robot.randomize``, Jakobi's "envelope of noise"): every mean
  scaled by a uniform factor, so that evolution prefers programs that work for
  any robot in it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from dogbot.sim.gait import GaitModel

_STREAM = 0x6A17  # keeps the envelope's draw apart from the simulator's noise of the same seed
_BUILD_STREAM = 0xB11D  # and the build's apart from both


def has_builds(gait: GaitModel) -> bool:
    """Does any behaviour's mean differ from robot to robot?"""
    return any(m.build_step_sd or m.build_turn_sd for m in gait.motions.values())


def episode_gait(base: GaitModel, step: float, turn: float, seed: int | None) -> GaitModel:
    """The episode's robot: ``base`` with every behaviour's mean step scaled by (1 + u),
    u uniform in [-step, step], and its mean turn by (1 + v), v uniform in [-turn, turn];
    then its build's offsets added, ``build_step_sd`` and ``build_turn_sd`` times unit noise."""
    n, key = len(base.motions), 0 if seed is None else seed
    rng = np.random.default_rng([_STREAM, key])
    factors = rng.uniform(-1.0, 1.0, (n, 2))
    builds = np.zeros((n, 2))
    if has_builds(base):
        builds = base.unit_noise(np.random.default_rng([_BUILD_STREAM, key]), 2 * n).reshape(n, 2)
    motions = {
        name: replace(m, step=m.step * (1 + step * f[0]) + m.build_step_sd * b[0],
                      turn=m.turn * (1 + turn * f[1]) + m.build_turn_sd * b[1], build_step_sd=0.0, build_turn_sd=0.0)
        for (name, m), f, b in zip(base.motions.items(), factors, builds)
    }
    return GaitModel(motions, base.distribution)
