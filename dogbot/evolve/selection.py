"""Ranking and choosing parents: truncation on fitness or on success rate, and lexicase.

``rank: fitness`` is the paper's truncation on mean fitness. ``rank: success``
puts the share of trials that reached the goal first and the mean fitness
second, so that a program that reaches the goal in 5 of 5 episodes beats one
that reaches it in 4 with a better mean. ``lexicase`` hands the per-trial
fitnesses to DEAP's automatic epsilon-lexicase selection: each parent is the
survivor of the trials taken one at a time in a random order, so programs
that fail any episode badly are rarely chosen. Its randomness comes from the
run's ``random.Random`` (DEAP draws from the global ``random`` module, which
is seeded from it for the call and then restored, under a lock so that runs
in threads of one process cannot interleave), so a resumed run selects exactly
as an uninterrupted one.
"""

from __future__ import annotations

import random
import threading
from collections.abc import Hashable, Sequence
from typing import Any

from deap import tools

from dogbot.evolve.memory import Record
from dogbot.evolve.scoring import Evaluation

_GLOBAL_RANDOM = threading.Lock()
"""Held while the global ``random`` state is the lexicase call's own."""


def success_rate(evaluation: Evaluation) -> float:
    """The share of the program's trials that reached the goal."""
    return sum(bool(t.terms["isGoal"]) for t in evaluation.trials) / len(evaluation.trials)


def rank_key(evaluation: Evaluation, rank: str) -> tuple[float, ...]:
    """Larger is better: mean fitness, or (success rate, mean fitness)."""
    if rank == "success":
        return (success_rate(evaluation), evaluation.fitness)
    return (evaluation.fitness,)


def entry_rank_key(entry: dict[str, Any], rank: str) -> tuple[float, ...]:
    """``rank_key`` of a stored entry (its ``evaluation`` as JSON), or, when the run has
    memory, of the pooled ``record`` it was ranked on."""
    if entry.get("record") is not None:
        return Record.from_json(entry["record"]).rank_key(rank)
    evaluation = entry["evaluation"]
    if rank == "success":
        trials = evaluation["trials"]
        return (sum(bool(t["terms"]["isGoal"]) for t in trials) / len(trials), evaluation["fitness"])
    return (evaluation["fitness"],)


def ranked(evaluations: Sequence[Evaluation], rank: str) -> list[int]:
    """Indices best first; ties keep their order, so the ranking is deterministic."""
    return best_first([rank_key(e, rank) for e in evaluations])


def best_first(scores: Sequence[tuple[float, ...]]) -> list[int]:
    """Indices of ``scores`` (rank keys, larger is better) best first, ties in their order."""
    return sorted(range(len(scores)), key=lambda i: tuple(-v for v in scores[i]))


def best_distinct(keys: Sequence[Hashable], sizes: Sequence[int], scores: Sequence[tuple[float, ...]],
                  count: int) -> list[int]:
    """The ``count`` best distinct behaviours (``keys``), each by the index of its smallest program,
    best first and the smaller of equals first. Copies of a behaviour share its score; looking at
    the whole population, not a window of its best, keeps many copies of a few from crowding out
    the rest (reproduction makes about 50 of 500)."""
    smallest: dict[Hashable, int] = {}
    for i, key in enumerate(keys):
        j = smallest.get(key)
        if j is None or sizes[i] < sizes[j]:
            smallest[key] = i
    return sorted(smallest.values(), key=lambda i: (tuple(-v for v in scores[i]), sizes[i], i))[:count]


class _Fitness:
    """The two attributes DEAP's lexicase reads: one value and one weight per case."""

    __slots__ = ("values", "weights")

    def __init__(self, values: tuple[float, ...]):
        self.values = values
        self.weights = (1.0,) * len(values)  # every case maximised


class _Candidate:
    __slots__ = ("index", "fitness")

    def __init__(self, index: int, values: tuple[float, ...]):
        self.index = index
        self.fitness = _Fitness(values)


def lexicase_parents(evaluations: Sequence[Evaluation], k: int, rng: random.Random) -> list[int]:
    """``k`` parents (indices, repeats allowed) by automatic epsilon-lexicase over the
    per-trial fitnesses. Every evaluation must have the same trials (the cases)."""
    cases = {len(e.trials) for e in evaluations}
    if len(cases) != 1:
        raise ValueError(f"lexicase needs the same trials for every program, got {sorted(cases)}")
    candidates = [_Candidate(i, tuple(t.fitness for t in e.trials)) for i, e in enumerate(evaluations)]
    seed = rng.getrandbits(64)
    with _GLOBAL_RANDOM:  # runs in threads of one process (a Dask worker's) take turns
        saved = random.getstate()
        random.seed(seed)
        try:
            chosen = tools.selAutomaticEpsilonLexicase(candidates, k)
        finally:
            random.setstate(saved)
    return [c.index for c in chosen]


def parent_order(evaluations: Sequence[Evaluation], order: list[int], method: str, parents: int, elite: int, rng: random.Random) -> list[int]:
    """The programs to breed from, best first (breeding copies the first ``elite``).
    ``order`` is the ranking; truncation keeps its head, lexicase keeps the elite
    and fills the rest by lexicase selection."""
    if method != "lexicase":
        return order[:parents]
    return order[:elite] + lexicase_parents(evaluations, parents - elite, rng) if parents > elite else order[:elite]
