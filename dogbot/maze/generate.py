"""Perfect grid mazes from a seed (``dogbot maze generate``).

A perfect maze has exactly one path between any two cells: the passages form
a spanning tree of the grid, carved here by randomised depth-first search
(the recursive backtracker, run with an explicit stack) from the start cell,
whose long winding corridors with few branches suit a walking robot better
than the many short dead ends of a uniform spanning tree. All randomness comes
from ``numpy.random.default_rng(seed)``.

The layout, in cm:

- cells of ``cell`` cm; the corridors are ``cell - wall_thickness`` wide, so
  ``cell`` must leave room for the robot to spin in place (its hull's half
  diagonal on either side, ``min_cell``);
- the walls that remain are merged into straight runs along the grid lines
  (the outer four are the maze's implicit bounds);
- a fillet, a short diagonal wall of ``fillet`` cm legs laid on the wall
  faces, in every concave corner (where two walls meet at a right angle with
  free space inside it), as the shipped mazes have in theirs: it keeps the
  robot from wedging its nose in the corner; it is checked to stay clear of
  the robot spinning at the cell's centre;
- the start at the centre of a corner cell (which corner: drawn), facing its
  open side (drawn when both are open);
- the goal at the centre of the cell farthest from the start along the maze's
  passages (ties: drawn), a circle of ``goal_radius`` cm;
- posts in a share ``posts`` of the through cells (none by default;
  ``dogbot.maze.posts``), from a generator of their own.

``maze_yaml`` writes the maze as a segment-form file (docs/maze-format.md)
whose bytes depend only on the parameters, so the same seed always gives the
same file; ``generated_maze`` builds the same ``Maze`` without the file.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from dogbot.maze.model import Goal, Maze, Wall
from dogbot.maze.posts import max_post_reach, post_walls
from dogbot.maze.schema import MAX_SIDE
from dogbot.robot import HALF_L, HALF_W, Pose

WALL_THICKNESS = 2.0
DEFAULT_CELL = 70.0
DEFAULT_FILLET = 10.0
DEFAULT_GOAL_RADIUS = 25.0
DEFAULT_POST_OFFSET = 10.0
DEFAULT_POST_LENGTH = 10.0
MAX_CELLS = 20
"""Columns or rows, at most: a 20 x 20 maze of 70 cm cells is 14 m across."""

SPIN_RADIUS = math.hypot(HALF_L, HALF_W)
"""The robot's hull spinning in place sweeps a circle of this radius (cm)."""

# (dx, dy) of the four neighbours, and the heading (degrees) that faces each.
STEPS = ((1, 0), (0, 1), (-1, 0), (0, -1))
HEADINGS = {(1, 0): 0, (0, 1): 90, (-1, 0): 180, (0, -1): 270}
CORNER_NAMES = {(0, 0): "lower left", (1, 0): "lower right", (0, 1): "upper left", (1, 1): "upper right"}

Cell = tuple[int, int]  # (column, row), row 0 at the bottom


def min_cell(wall_thickness: float = WALL_THICKNESS) -> float:
    """The narrowest cell whose corridor lets the robot spin in place."""
    return 2 * SPIN_RADIUS + wall_thickness


def max_fillet(cell: float, wall_thickness: float = WALL_THICKNESS) -> float:
    """The longest fillet leg that keeps the robot spinning at a cell's centre clear of it:
    the diagonal's centre line lies (cell/2 - t/2)·√2 - leg/√2 from the centre, and its face
    t/2 nearer (the loader checks the body against the faces)."""
    return cell - wall_thickness - (SPIN_RADIUS + wall_thickness / 2) * math.sqrt(2)


@dataclass(frozen=True)
class MazeParameters:
    """What ``dogbot maze generate`` takes: the seed and the grid."""

    seed: int
    cols: int
    rows: int
    cell: float = DEFAULT_CELL
    fillet: float = DEFAULT_FILLET
    goal_radius: float = DEFAULT_GOAL_RADIUS
    posts: float = 0.0  # the share of through cells given a post (dogbot.maze.posts); 0: none
    post_offset: float = DEFAULT_POST_OFFSET
    post_length: float = DEFAULT_POST_LENGTH

    def problems(self) -> Iterator[tuple[str, str]]:
        """(option, what is wrong) for every parameter out of range."""
        if self.seed < 0:
            yield "seed", f"must be 0 or more, got {self.seed}"
        for name, value in (("cols", self.cols), ("rows", self.rows)):
            if not 1 <= value <= MAX_CELLS:
                yield name, f"must be 1 to {MAX_CELLS}, got {value}"
        if self.cols * self.rows < 2:
            yield "cols", "a maze needs at least two cells"
        longest = max(self.cols, self.rows, 1)
        if not self.cell >= min_cell():
            yield "cell", (f"must be at least {min_cell():.1f} cm (the robot spinning in place sweeps a circle "
                           f"of {2 * SPIN_RADIUS:.1f} cm, plus the wall), got {self.cell:g}")
        elif not self.cell * longest <= MAX_SIDE:  # (inf and nan too)
            yield "cell", (f"must be at most {MAX_SIDE / longest:g} cm for {longest} cells in a row (a maze side is "
                           f"at most {MAX_SIDE:g} cm), got {self.cell:g}")
        elif not 0 <= self.fillet <= max_fillet(self.cell):
            yield "fillet", f"must be 0 to {max_fillet(self.cell):.1f} cm for {self.cell:g} cm cells, got {self.fillet:g}"
        if not 0 < self.goal_radius <= self.cell / 2 - WALL_THICKNESS / 2:
            yield "goal_radius", f"must be more than 0 and at most half the corridor ({self.cell / 2 - 1:g} cm), got {self.goal_radius:g}"
        if not 0 <= self.posts <= 1:
            yield "posts", f"must be a share, 0 to 1, got {self.posts:g}"
        if not self.post_offset > 0:
            yield "post_offset", f"must be more than 0 cm (a post off its wall, not a fin), got {self.post_offset:g}"
        if not self.post_length > 0:
            yield "post_length", f"must be more than 0 cm, got {self.post_length:g}"
        reach = max_post_reach(self.cell, WALL_THICKNESS, SPIN_RADIUS)
        if self.posts > 0 and not self.post_offset + self.post_length <= reach:
            yield "post_length", (f"a post may reach at most {reach:.1f} cm from its wall in {self.cell:g} cm cells "
                                  f"(the robot must spin in place beside it), got {self.post_offset:g} + {self.post_length:g}")


@dataclass(frozen=True)
class Layout:
    """A perfect maze on the grid: which neighbouring cells are joined, where it starts and ends."""

    cols: int
    rows: int
    passages: frozenset[frozenset[Cell]]  # each an unordered pair of neighbouring cells
    start: Cell
    heading: int  # degrees: the start faces an open side
    goal: Cell
    path_cells: int  # passages between start and goal

    def is_open(self, a: Cell, b: Cell) -> bool:
        return frozenset((a, b)) in self.passages


def _neighbours(cell: Cell, cols: int, rows: int) -> list[Cell]:
    x, y = cell
    return [(x + dx, y + dy) for dx, dy in STEPS if 0 <= x + dx < cols and 0 <= y + dy < rows]


def carve(cols: int, rows: int, start: Cell, rng: np.random.Generator) -> frozenset[frozenset[Cell]]:
    """Randomised depth-first search from ``start``: the passages of a perfect maze."""
    visited = {start}
    stack = [start]
    passages: set[frozenset[Cell]] = set()
    while stack:
        fresh = [n for n in _neighbours(stack[-1], cols, rows) if n not in visited]
        if not fresh:
            stack.pop()
            continue
        chosen = fresh[int(rng.integers(len(fresh)))]
        passages.add(frozenset((stack[-1], chosen)))
        visited.add(chosen)
        stack.append(chosen)
    return frozenset(passages)


def _distances(layout_passages: frozenset[frozenset[Cell]], cols: int, rows: int, start: Cell) -> dict[Cell, int]:
    """Passages from ``start`` to every cell (breadth first over the tree)."""
    distance = {start: 0}
    frontier = [start]
    while frontier:
        following = []
        for cell in frontier:
            for n in _neighbours(cell, cols, rows):
                if n not in distance and frozenset((cell, n)) in layout_passages:
                    distance[n] = distance[cell] + 1
                    following.append(n)
        frontier = following
    return distance


def layout(seed: int, cols: int, rows: int) -> Layout:
    """The maze of ``seed``: corner, passages, start heading, goal, in that order of draws."""
    rng = np.random.default_rng(seed)
    corner = sorted(CORNER_NAMES)[int(rng.integers(4))]
    start = (corner[0] * (cols - 1), corner[1] * (rows - 1))
    passages = carve(cols, rows, start, rng)
    open_sides = [n for n in _neighbours(start, cols, rows) if frozenset((start, n)) in passages]
    facing = open_sides[int(rng.integers(len(open_sides)))]
    distance = _distances(passages, cols, rows, start)
    farthest = max(distance.values())
    candidates = sorted(cell for cell, d in distance.items() if d == farthest)
    goal = candidates[int(rng.integers(len(candidates)))]
    heading = HEADINGS[(facing[0] - start[0], facing[1] - start[1])]
    return Layout(cols, rows, passages, start, heading, goal, farthest)


def _runs(edges: list[bool]) -> list[tuple[int, int]]:
    """Consecutive True edges merged: (first, one past the last)."""
    runs, begin = [], None
    for i, edge in enumerate([*edges, False]):
        if edge and begin is None:
            begin = i
        elif not edge and begin is not None:
            runs.append((begin, i))
            begin = None
    return runs


def _walled(plan: Layout, a: Cell, b: Cell) -> bool:
    """Is there a wall between grid positions a and b (either may lie outside: the bounds)?"""
    inside = [0 <= x < plan.cols and 0 <= y < plan.rows for x, y in (a, b)]
    if not all(inside):
        return any(inside)
    return not plan.is_open(a, b)


def grid_walls(plan: Layout, cell: float) -> list[Wall]:
    """The inner walls as merged straight runs (the bounds are implicit)."""
    walls: list[Wall] = []
    for x in range(1, plan.cols):  # vertical grid lines, between columns x-1 and x
        edges = [_walled(plan, (x - 1, y), (x, y)) for y in range(plan.rows)]
        walls += [(x * cell, a * cell, x * cell, b * cell) for a, b in _runs(edges)]
    for y in range(1, plan.rows):
        edges = [_walled(plan, (x, y - 1), (x, y)) for x in range(plan.cols)]
        walls += [(a * cell, y * cell, b * cell, y * cell) for a, b in _runs(edges)]
    return walls


def fillets(plan: Layout, cell: float, leg: float, thickness: float = WALL_THICKNESS) -> list[Wall]:
    """A diagonal across every concave corner: at each grid point, for each of the four
    cells round it, when both walls bounding that cell at the point are there."""
    if leg <= 0:
        return []
    half = thickness / 2
    out: list[Wall] = []
    for vy in range(plan.rows + 1):
        for vx in range(plan.cols + 1):
            for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):  # the cell to the upper right, upper left, ...
                here = (vx if sx > 0 else vx - 1, vy if sy > 0 else vy - 1)
                if not (0 <= here[0] < plan.cols and 0 <= here[1] < plan.rows):
                    continue
                # The wall along the grid line x = vx beside this cell, and the one along y = vy.
                side = _walled(plan, here, (here[0] - sx, here[1]))
                floor = _walled(plan, here, (here[0], here[1] - sy))
                if side and floor:
                    x0, y0 = vx * cell + sx * half, vy * cell + sy * half  # the corner of the wall faces
                    out.append((x0 + sx * leg, y0, x0, y0 + sy * leg))
    return out


def maze_name(parameters: MazeParameters) -> str:
    return f"gen-{parameters.cols}x{parameters.rows}-s{parameters.seed}"


def _centre(cell: Cell, size: float) -> tuple[float, float]:
    return ((cell[0] + 0.5) * size, (cell[1] + 0.5) * size)


def describe(parameters: MazeParameters, plan: Layout, post_count: int) -> str:
    p = parameters
    corner = CORNER_NAMES[(int(plan.start[0] > 0), int(plan.start[1] > 0))]
    posts, post_options = "", ""
    if p.posts > 0:  # (a maze without posts keeps the text it had before there were any)
        posts = (f" {post_count} posts of {_num(p.post_length)} cm across corridors, {_num(p.post_offset)} cm off a "
                 f"side wall (in a share of {_num(p.posts)} of the through cells).")
        post_options = f" --posts {_num(p.posts)} --post-offset {_num(p.post_offset)} --post-length {_num(p.post_length)}"
    return (f"A perfect maze (randomised depth-first search), {p.cols} x {p.rows} cells of {_num(p.cell)} cm, "
            f"seed {p.seed}: the start in the {corner} corner facing {plan.heading} degrees, the goal "
            f"{plan.path_cells} cells away along the passages (the farthest cell). Fillets of {_num(p.fillet)} cm in "
            f"the concave corners.{posts} Made by: dogbot maze generate --seed {p.seed} --cols {p.cols} --rows {p.rows} "
            f"--cell {_num(p.cell)} --fillet {_num(p.fillet)} --goal-radius {_num(p.goal_radius)}{post_options}")


def _num(value: float) -> str:
    """A coordinate as the file writes it: an integer when it is one, else up to 6 digits."""
    value = round(float(value), 6) + 0.0  # + 0.0: no "-0"
    return str(int(value)) if value.is_integer() else f"{value:.6g}"


def picture(plan: Layout) -> list[str]:
    """The layout as text, top row first ('S' start, 'G' goal), for the file's header."""
    lines = []
    for y in reversed(range(plan.rows)):
        top = "+"
        middle = "|"
        for x in range(plan.cols):
            top += ("---" if _walled(plan, (x, y), (x, y + 1)) else "   ") + "+"
            mark = "S" if (x, y) == plan.start else "G" if (x, y) == plan.goal else " "
            middle += f" {mark} " + ("|" if _walled(plan, (x, y), (x + 1, y)) else " ")
        lines += [top, middle]
    lines.append("+" + "---+" * plan.cols)
    return lines


@dataclass(frozen=True)
class Generated:
    """A generated maze: its parameters, layout and segment walls (inner walls, fillets, then its
    ``posts`` posts)."""

    parameters: MazeParameters
    plan: Layout
    walls: tuple[Wall, ...]
    posts: int = 0

    @property
    def width(self) -> float:
        return self.plan.cols * self.parameters.cell

    @property
    def height(self) -> float:
        return self.plan.rows * self.parameters.cell

    def yaml(self) -> str:
        """The maze file's text: a header picture as comments, then the keys of docs/maze-format.md."""
        p, plan = self.parameters, self.plan
        (sx, sy), (gx, gy) = _centre(plan.start, p.cell), _centre(plan.goal, p.cell)
        lines = [f"# {line}" for line in picture(plan)]
        lines += [
            f"name: {maze_name(p)}",
            f"description: >-\n  {describe(p, plan, self.posts)}",
            f"bounds: [{_num(self.width)}, {_num(self.height)}]",
            f"wall_thickness: {_num(WALL_THICKNESS)}",
            "walls:" if self.walls else "walls: []",
            *(f"  - [{', '.join(_num(v) for v in wall)}]" for wall in self.walls),
            f"start: {{x: {_num(sx)}, y: {_num(sy)}, heading: {plan.heading}}}",
            f"goal: {{x: {_num(gx)}, y: {_num(gy)}, radius: {_num(p.goal_radius)}}}",
        ]
        return "\n".join(lines) + "\n"

    def maze(self, source: str = "") -> Maze:
        """The Maze the loader makes of ``yaml()`` (numbers rounded as the file writes them)."""
        p, plan = self.parameters, self.plan
        (sx, sy), (gx, gy) = _centre(plan.start, p.cell), _centre(plan.goal, p.cell)
        exact = lambda value: float(_num(value))  # noqa: E731 - the value the file holds
        return Maze(
            name=maze_name(p),
            description=describe(p, plan, self.posts),
            width=exact(self.width),
            height=exact(self.height),
            walls=tuple(tuple(exact(v) for v in wall) for wall in self.walls),  # type: ignore[misc]
            start=Pose(exact(sx), exact(sy), math.radians(plan.heading)),
            goal=Goal(exact(gx), exact(gy), exact(p.goal_radius)),
            wall_thickness=WALL_THICKNESS,
            sha256=hashlib.sha256(self.yaml().encode()).hexdigest(),
            source=source,
        )


def generate(parameters: MazeParameters) -> Generated:
    """The maze of ``parameters`` (assumed valid: see ``MazeParameters.problems``)."""
    plan = layout(parameters.seed, parameters.cols, parameters.rows)
    p = parameters
    posts = post_walls(plan, p.seed, p.cell, p.posts, p.post_offset, p.post_length, WALL_THICKNESS)
    walls = grid_walls(plan, p.cell) + fillets(plan, p.cell, p.fillet) + posts
    return Generated(parameters, plan, tuple(walls), len(posts))
