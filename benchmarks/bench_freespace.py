"""Geodesic distance field: build time per shipped maze and the cost of one lookup.

    python benchmarks/bench_freespace.py [--lookups N] [--quick]

The lookup runs at every simulator step of a geodesic-fitness run; it prints
that cost last, in microseconds.
"""

from __future__ import annotations

import time
from pathlib import Path

from sizes import parse_sizes

from dogbot.maze.freespace import geodesic_distance_field
from dogbot.maze.loader import load_maze

MAZES = sorted((Path(__file__).resolve().parents[1] / "mazes").glob("maze*.yaml"))


def main() -> None:
    args = parse_sizes(__doc__, {"lookups": (100_000, 10_000, "distance lookups timed")})
    field = None
    for path in MAZES:
        maze = load_maze(path)
        geodesic_distance_field.cache_clear()
        start = time.perf_counter()
        field = geodesic_distance_field(maze)
        print(f"{maze.name}: field built in {time.perf_counter() - start:.3f} s")
    assert field is not None
    n = args.lookups
    start = time.perf_counter()
    for i in range(n):
        field.distance(100.0 + (i % 50), 60.0)
    print(f"lookup: {(time.perf_counter() - start) / n * 1e6:.2f} us per call")


if __name__ == "__main__":
    main()
