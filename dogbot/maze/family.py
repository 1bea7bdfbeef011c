"""A maze family: the generator's settings and disjoint seed ranges to train and test on.

In a config, ``maze:`` may be a family instead of a file::

    maze:
      cols: [3, 4]          # cells across: a number, or [min, max] drawn per maze
      rows: [3, 4]
      cell: 70              # cm (dogbot maze generate's options, same defaults)
      train: [0, 999999]    # the seeds evolution draws its mazes from (inclusive)
      test: [1000000, 1099999]   # the seeds validation runs in, in order
      per_generation: 4     # mazes per generation, shared by every program
      test_share: 0.25      # of the layouts, kept for testing only (by a hash of each layout)
      solvable: {programs: [feeler_follower, left_on_contact], trials: 4, min_rate: 0.5}

Maze ``s`` of a family is ``dogbot maze generate --seed s`` with its columns and
rows drawn (when given as ranges) from a generator of their own seeded by
``s``, so one seed is one maze whatever else the config says. ``solvable``
keeps only the layouts some reference program solves, which is a selection
(dogbot.evolve.family says how, and why).

Train and test are disjoint by layout, not only by seed: the generator makes
few distinct layouts on small grids (a 3 x 3 family a few dozen), so a million
train seeds would hold every test layout many times. A layout's hash puts it in
one split (``test_share`` of them in test), a draw takes only its split's
layouts, and the test mazes are distinct layouts in the test range's order.

``drawn`` is set by dogbot, not by hand: the seeds of the mazes a config stands
for right now (one generation's draw, or one test maze).
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, Field, ValidationInfo, field_validator, model_validator
from pydantic_core import PydanticCustomError

from dogbot.limits import MAX_TRIALS
from dogbot.maze.generate import (DEFAULT_CELL, DEFAULT_FILLET, DEFAULT_GOAL_RADIUS, DEFAULT_POST_LENGTH,
                                  DEFAULT_POST_OFFSET, MazeParameters, generate, layout)
from dogbot.maze.loader import check_maze
from dogbot.maze.model import Maze
from dogbot.validation import Schema, describe

MAX_SEED = 2**63 - 1
SIZE_STREAM = 0x51E  # keeps the size draw apart from the layout's own generator of the same seed
ReferenceName = Literal["wall_follower", "feeler_follower", "left_on_contact"]
"""The reference programs a ``solvable`` filter may name (dogbot.evolve.reference.NAMED_PROGRAMS)."""
DEFAULT_FILTER = ("feeler_follower", "left_on_contact")
"""A filter's programs unless it names its own: the shipped mazes' references since simulator
model 4 (the wall follower, before it, rejects a fifth of the generalist's layouts there)."""

Seed = Annotated[int, Field(ge=0, le=MAX_SEED)]


def _pair(what: str, allow_single: bool) -> Any:
    """A before-validator for ``[first, last]`` (or a lone number, meaning [n, n])."""

    def check(value: Any) -> Any:
        if allow_single and type(value) is int:
            return (value, value)
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            expected = f"a {what} or [min, max]" if allow_single else f"[first, last] {what}s"
            raise PydanticCustomError("pair", f"expected {expected}, got {{got}}", {"got": describe(value)})
        return tuple(value)

    return BeforeValidator(check)


SizeRange = Annotated[tuple[Annotated[int, Field(ge=1, le=20)], Annotated[int, Field(ge=1, le=20)]], _pair("number of cells", True)]
SeedRange = Annotated[tuple[Seed, Seed], _pair("seed", False)]


class SolvableSpec(Schema):
    """Keep a layout only when one of ``programs`` reaches the goal in at least ``min_rate``
    of ``trials`` probe episodes there (a selection of the generator's layouts)."""

    programs: Annotated[list[ReferenceName], Field(min_length=1)] = list(DEFAULT_FILTER)
    trials: int = Field(4, ge=1, le=MAX_TRIALS)
    min_rate: float = Field(0.5, gt=0, le=1)


class MazeFamily(Schema):
    cols: SizeRange = (4, 4)
    rows: SizeRange = (4, 4)
    cell: float = Field(DEFAULT_CELL, gt=0, le=500)
    fillet: float = Field(DEFAULT_FILLET, ge=0)
    goal_radius: float = Field(DEFAULT_GOAL_RADIUS, gt=0)
    # Posts across the straight corridors (dogbot.maze.posts): the share of the through cells given one.
    posts: float = Field(0.0, ge=0, le=1)
    post_offset: float = Field(DEFAULT_POST_OFFSET, gt=0)
    post_length: float = Field(DEFAULT_POST_LENGTH, gt=0)
    train: SeedRange
    test: SeedRange
    per_generation: int = Field(4, ge=1, le=100)
    test_share: float | None = Field(0.25, gt=0, lt=1)  # of the layouts, set aside for testing by a hash of each
    # (null: the seed ranges alone split, as before the split by layout; runs stored then keep it)
    solvable: SolvableSpec | None = None
    drawn: list[Seed] = []

    @model_validator(mode="before")
    @classmethod
    def _stored_before_the_layout_split(cls, data: Any) -> Any:
        # dogbot writes ``drawn`` into every family it stores (run folders, records); one without
        # ``test_share`` was stored under the seed split, and keeps it: its run resumes, reports and
        # validates as it was made, and is not grouped with runs of the split by layout.
        if isinstance(data, dict) and "drawn" in data and "test_share" not in data:
            return {**data, "test_share": None}
        return data

    @field_validator("cols", "rows", "train", "test")
    @classmethod
    def _ordered(cls, value: tuple[int, int]) -> tuple[int, int]:
        if value[0] > value[1]:
            raise ValueError(f"[{value[0]}, {value[1]}]: the first is larger than the last")
        return value

    @field_validator("test")
    @classmethod
    def _disjoint(cls, test: tuple[int, int], info: ValidationInfo) -> tuple[int, int]:
        train = info.data.get("train")
        if train is not None and test[0] <= train[1] and train[0] <= test[1]:
            raise ValueError(f"seeds {test[0]}-{test[1]} overlap maze.train ({train[0]}-{train[1]}): "
                             "a test maze must never be trained on")
        return test

    @model_validator(mode="after")
    def _consistent(self) -> "MazeFamily":
        if self.train[1] - self.train[0] + 1 < self.per_generation:
            raise ValueError(f"per_generation: {self.per_generation} mazes per generation, but train holds "
                             f"{self.train[1] - self.train[0] + 1} seeds")
        # The smallest and the largest grid the ranges can draw (cols and rows are drawn apart).
        for cols, rows in ((self.cols[0], self.rows[0]), (self.cols[1], self.rows[1])):
            for option, problem in self._parameters(0, cols, rows).problems():
                raise ValueError(f"{option}: {problem}" + (f" ({cols} x {rows} can be drawn)" if option == "cols" else ""))
        return self

    def seeds(self, split: str) -> tuple[int, int]:
        """The [first, last] seeds of ``split``: "train" or "test"."""
        return self.train if split == "train" else self.test

    def parameters(self, seed: int) -> MazeParameters:
        """Maze ``seed``'s generator options: its size drawn from the seed when given as a range."""
        rng = np.random.default_rng([SIZE_STREAM, seed])
        cols = int(rng.integers(self.cols[0], self.cols[1] + 1))
        rows = int(rng.integers(self.rows[0], self.rows[1] + 1))
        return self._parameters(seed, cols, rows)

    def _parameters(self, seed: int, cols: int, rows: int) -> MazeParameters:
        return MazeParameters(seed, cols, rows, self.cell, self.fillet, self.goal_radius, self.posts,
                              self.post_offset, self.post_length)

    def maze(self, seed: int) -> Maze:
        """Maze ``seed`` of this family, checked as the loader checks a file."""
        return checked_maze(self.parameters(seed))

    def layout_key(self, seed: int) -> str:
        """What makes maze ``seed`` the maze it is (grid, passages, start, heading, goal), as a hash:
        many seeds give one layout (a 3 x 3 grid has a few dozen), and the key tells them apart."""
        return _layout_key(self.parameters(seed))

    def split_of(self, seed: int) -> str:
        """"test" or "train": the split maze ``seed``'s layout belongs to, by its hash alone, so that
        no layout is in both, whichever seeds reach it (the seed ranges only order the draws).
        Under the seed split (``test_share`` null) the seed's range says."""
        if self.test_share is None:
            return "test" if self.test[0] <= seed <= self.test[1] else "train"
        return "test" if int(self.layout_key(seed)[:16], 16) < self.test_share * 2**64 else "train"

    def draw_key(self, seed: int) -> str:
        """What a draw takes once: the layout, or under the seed split (which did not tell layouts
        apart) the seed."""
        return f"seed {seed}" if self.test_share is None else self.layout_key(seed)

    def describe(self) -> str:
        span = lambda pair: str(pair[0]) if pair[0] == pair[1] else f"{pair[0]}-{pair[1]}"  # noqa: E731
        posts = f", posts in {self.posts:.0%} of the through cells" if self.posts > 0 else ""
        return f"generated perfect mazes, {span(self.cols)} x {span(self.rows)} cells of {self.cell:g} cm{posts}"


@lru_cache(maxsize=65536)
def _layout_key(parameters: MazeParameters) -> str:
    plan = layout(parameters.seed, parameters.cols, parameters.rows)
    passages = sorted(sorted(pair) for pair in plan.passages)
    text = json.dumps([plan.cols, plan.rows, passages, plan.start, plan.heading, plan.goal])
    return hashlib.sha256(text.encode()).hexdigest()


@lru_cache(maxsize=512)
def checked_maze(parameters: MazeParameters) -> Maze:
    """The generated maze, through the loader's geometric checks (cached: a family's
    mazes come back every generation in validation and in the workers)."""
    maze = generate(parameters).maze(source=f"generated maze (seed {parameters.seed})")
    check_maze(maze, source=maze.source)
    return maze
