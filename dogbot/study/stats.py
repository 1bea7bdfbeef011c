"""The statistics of a comparison: Koza's computational effort (Wilson intervals: dogbot.binomial)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Effort:
    """Koza's E: the fewest individuals to process to find a solution with probability z."""

    individuals: float  # math.inf when no run succeeded
    generation: int | None  # i*, where the minimum is reached
    runs_needed: int | None  # R(z) at i*


@dataclass(frozen=True)
class EpisodeEffort:
    """Koza's E measured in episodes: the fewest episodes to spend, in independent runs,
    to find a solution with probability z. The same measure for GP and the baselines."""

    episodes: float  # math.inf when no run succeeded
    at: int | None  # e*: the episodes per run where the minimum is reached
    runs_needed: int | None  # R(z) at e*


def episode_effort(solved_episodes: Sequence[int | None], z: float = 0.99) -> EpisodeEffort:
    """E = min over e of e · R(z, P(e)), P(e) the share of runs solved within e episodes.

    ``solved_episodes`` has one entry per finished run: the episodes it ran up to
    its solution, or None. Koza's E with time counted in episodes rather than
    generations: every run must have been allowed the same episode budget."""
    best = EpisodeEffort(math.inf, None, None)
    solved = sorted(e for e in solved_episodes if e is not None)
    for i, episodes in enumerate(solved):
        r = runs_needed((i + 1) / len(solved_episodes), z)
        if episodes * r < best.episodes:
            best = EpisodeEffort(episodes * r, episodes, r)
    return best


def individuals_processed(generation: int, population: int, offspring: int) -> int:
    """Programs evaluated by the end of ``generation``: the initial population, then
    ``offspring`` new ones per generation (Koza's M·(i+1) when both are M)."""
    return population + generation * offspring


def runs_needed(probability: float, z: float) -> int:
    """R(z) = ceil(ln(1-z) / ln(1-P)): independent runs for success with probability z."""
    if probability >= 1.0:
        return 1
    # round() first: the ratio of two logs is often an integer up to rounding error
    # (P = 0.9, z = 0.99 gives 1.9999999999999996), and ceil would then add a run.
    return math.ceil(round(math.log(1 - z) / math.log(1 - probability), 9))


def cumulative_success(solved_at: Sequence[int | None], runs: int, last_generation: int) -> list[float]:
    """P(M, i) for i = 0..last_generation: the share of ``runs`` solved by generation i."""
    return [sum(1 for g in solved_at if g is not None and g <= i) / runs for i in range(last_generation + 1)]


def koza_effort(
    solved_at: Sequence[int | None], last_generation: int, population: int, offspring: int, z: float = 0.99
) -> Effort:
    """E = min over i of I(i, z) = N(i) · R(z), N(i) the individuals processed by generation i.

    ``solved_at`` has one entry per finished run: the generation it was solved in, or None.
    Every run must have been allowed to go to ``last_generation``."""
    if not solved_at:
        return Effort(math.inf, None, None)
    best = Effort(math.inf, None, None)
    for i, p in enumerate(cumulative_success(solved_at, len(solved_at), last_generation)):
        if p == 0:
            continue
        r = runs_needed(p, z)
        cost = individuals_processed(i, population, offspring) * r
        if cost < best.individuals:
            best = Effort(cost, i, r)
    return best
