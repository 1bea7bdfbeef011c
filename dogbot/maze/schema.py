"""The maze file's YAML schema (pydantic v2): shapes and types only.

Checks that need geometry (inside the bounds, clear of walls, reachable) live in
``dogbot.maze.loader``; they run after this schema has accepted the file.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, Strict
from pydantic_core import PydanticCustomError

from dogbot.validation import Schema, describe

Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
"""A finite YAML number; an integer is accepted, a string or boolean is not."""

Length = Annotated[float, Strict(), Field(allow_inf_nan=False, gt=0)]


def _exactly(count: int) -> Callable[[Any], Any]:
    """A before-validator that wants a list of exactly ``count`` items (YAML gives lists, not tuples)."""

    def check(value: Any) -> Any:
        if not isinstance(value, (list, tuple)):
            raise PydanticCustomError("list_of_n", f"expected a list of {count} numbers, got {{got}}", {"got": describe(value)})
        if len(value) != count:
            raise PydanticCustomError("list_of_n", f"expected {count} numbers, got {{n}}", {"n": len(value)})
        return tuple(value)

    return check


WallSpec = Annotated[tuple[Number, Number, Number, Number], BeforeValidator(_exactly(4))]
MAX_SIDE = 2000.0
"""cm: a maze side is at most 20 m, so a free-space grid stays small."""
Side = Annotated[Length, Field(le=MAX_SIDE)]
BoundsSpec = Annotated[tuple[Side, Side], BeforeValidator(_exactly(2))]


class StartSpec(Schema):
    x: Number
    y: Number
    heading: Annotated[Number, Field(ge=-360, le=360)]
    """Degrees counter-clockwise from +x."""


class GoalSpec(Schema):
    x: Number
    y: Number
    radius: Side  # no larger than a maze can be


class MazeSpec(Schema):
    """One maze file as written: cm and degrees."""

    name: Annotated[str, Strict(), Field(min_length=1)]
    description: Annotated[str, Strict()] = ""
    bounds: BoundsSpec
    wall_thickness: Annotated[Length, Field(le=50)] = 2.0
    walls: list[WallSpec] = []
    start: StartSpec
    goal: GoalSpec
