"""The calls the simulator's substep loop makes, chosen once per robot.

The loop (``MazeSim._drive``) is most of a contact cycle's Python cost. pymunk's
attribute assignment goes through a per-attribute ``__setattr__`` hook, so the
property accessors themselves are cheaper; cheaper still are the Chipmunk
functions those accessors and ``Space.step`` wrap, called on the objects' C
handles: the same C calls, so the same numbers, at a third of the cost.
``Space.step``'s Python part only handles adds and removes made during a step,
and the simulator's contact callbacks make none. Where a pymunk version lacks
these names, and in reference mode, the public API serves.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import pymunk

try:
    from pymunk._chipmunk import lib as _chipmunk
except ImportError:  # pragma: no cover - depends on pymunk's internals
    _chipmunk = None

get_angle = pymunk.Body.angle.fget
set_angle = pymunk.Body.angle.fset
get_position = pymunk.Body.position.fget
set_position = pymunk.Body.position.fset
set_velocity = pymunk.Body.velocity.fset
set_spin = pymunk.Body.angular_velocity.fset
ZERO = (0.0, 0.0)


class DriveCalls(NamedTuple):
    """What the substep loop calls, each function with the handle it takes first."""

    step: Callable[[Any, float], None]
    space: Any
    body: Any
    control: Any
    get_angle: Callable[[Any], float]
    get_position: Callable[[Any], Any]  # the result has .x and .y
    set_velocity: Callable[[Any, tuple[float, float]], None]
    set_spin: Callable[[Any, float], None]


def clear_bias(body: pymunk.Body) -> bool:
    """Drop the position correction the contact solver left on ``body`` for its next
    step (Chipmunk's bias velocities, which pymunk does not expose): a position
    update of zero length moves nothing and zeroes them. False where pymunk lacks
    the call; the caller then needs a new body."""
    handle = getattr(body, "_body", None)
    if _chipmunk is None or handle is None or not hasattr(_chipmunk, "cpBodyUpdatePosition"):
        return False
    _chipmunk.cpBodyUpdatePosition(handle, 0.0)
    return True


def drive_calls(space: pymunk.Space, body: pymunk.Body, control: pymunk.Body, *, public: bool = False) -> DriveCalls:
    """Chipmunk's functions on C handles, or with ``public`` (or a pymunk without
    them) pymunk's public methods on the objects."""
    handles = (getattr(space, "_space", None), getattr(body, "_body", None), getattr(control, "_body", None))
    if public or _chipmunk is None or None in handles:
        return DriveCalls(pymunk.Space.step, space, body, control, get_angle, get_position, set_velocity, set_spin)
    c = _chipmunk
    return DriveCalls(
        c.cpSpaceStep, *handles, c.cpBodyGetAngle, c.cpBodyGetPosition, c.cpBodySetVelocity, c.cpBodySetAngularVelocity
    )
