"""Novelty search (Lehman & Stanley, Evolutionary Computation 19(2), 2011).

A program's behaviour is where the robot ends (mean final x, y over its
trials; with several mazes, one such pair per maze). Its novelty is the mean distance to its ``k`` nearest neighbours
among the other behaviours of the generation and the archive. A program
enters the archive when its novelty exceeds a threshold; the threshold rises
by 20 % when more than ``archive_max_additions`` enter in one generation and
falls by 5 % after a generation in which none enters, so the archive grows
steadily whatever the scale of the behaviour space. Selection ranks programs
on a blend of novelty and fitness ranks; the goal still ends the run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from dogbot.config import SelectionConfig

RAISE, LOWER = 1.2, 0.95


@dataclass
class NoveltyArchive:
    """The archive and its adaptive threshold: saved in every checkpoint."""

    threshold: float
    points: list[list[float]] = field(default_factory=list)

    def to_json(self) -> dict:
        return {"threshold": self.threshold, "points": self.points}

    @classmethod
    def from_json(cls, data: dict | None, initial_threshold: float) -> "NoveltyArchive":
        if not data:
            return cls(initial_threshold)
        return cls(float(data["threshold"]), [list(map(float, p)) for p in data["points"]])


def novelty_scores(behaviours: np.ndarray, archive: np.ndarray, k: int) -> np.ndarray:
    """Mean distance of each behaviour to its k nearest others (population minus itself, plus archive)."""
    others = np.vstack([behaviours, archive]) if len(archive) else behaviours
    distances = _distances(behaviours, others)
    n = len(behaviours)
    distances[np.arange(n), np.arange(n)] = np.inf  # not its own neighbour
    k = min(k, others.shape[0] - 1)
    if k <= 0:
        return np.zeros(n)
    nearest = np.partition(distances, k - 1, axis=1)[:, :k]
    return nearest.mean(axis=1)


def _distances(points: np.ndarray, others: np.ndarray) -> np.ndarray:
    """Euclidean distances from every point to every other, summed one coordinate at
    a time: the numbers ``np.linalg.norm(points[:, None] - others[None], axis=2)``
    gives, bit for bit (the same squares added in the same order), without its
    slow reduction over a short last axis (7x the time, in a generation's
    serial part that grows with the archive)."""
    squares = np.zeros((len(points), len(others)))
    for axis in range(points.shape[1]):
        difference = points[:, axis, None] - others[None, :, axis]
        squares += difference * difference
    return np.sqrt(squares, out=squares)


def _rank01(values: Sequence[float]) -> np.ndarray:
    """Rank normalised to [0, 1], 1 for the largest; ties share the lower rank order by index."""
    values = np.asarray(values, dtype=float)
    order = np.argsort(-values, kind="stable")
    ranks = np.empty(len(values))
    ranks[order] = np.arange(len(values))
    return 1.0 - ranks / max(len(values) - 1, 1)


def novelty_order(
    behaviours: Sequence[Sequence[float]],
    fitnesses: Sequence[float],
    archive: NoveltyArchive,
    selection: SelectionConfig,
) -> tuple[list[int], np.ndarray]:
    """Indices best first by the blended score, and the novelty of each program.
    Updates the archive (additions and threshold) as a side effect."""
    points = np.asarray(behaviours, dtype=float)
    stored = np.asarray(archive.points, dtype=float).reshape(-1, points.shape[1])
    novelty = novelty_scores(points, stored, selection.k)
    added = [i for i in np.argsort(-novelty, kind="stable") if novelty[i] > archive.threshold]
    for i in added:
        archive.points.append([float(v) for v in points[i]])
    if len(added) > selection.archive_max_additions:
        archive.threshold *= RAISE
    elif not added:
        archive.threshold *= LOWER
    w = selection.novelty_weight
    score = w * _rank01(novelty) + (1 - w) * _rank01(fitnesses)
    order = sorted(range(len(points)), key=lambda i: (-score[i], i))
    return order, novelty
