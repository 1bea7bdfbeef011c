"""The pool's task cut and its results."""

import random

from dogbot.config import load_config
import heapq
import math

from dogbot.evolve.pool import LocalPool, chunk_keys
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset


def test_chunks_keep_every_key_once_in_order():
    keys = [("tokens", (str(i),)) for i in range(101)]
    for slots in (1, 2, 3, 8):
        chunks = chunk_keys(keys, slots)
        assert [k for chunk in chunks for k in chunk] == keys
        assert all(chunks)
    assert chunk_keys([], 2) == []


def makespan(chunks: list[list], slots: int) -> int:
    """When the last of ``slots`` workers finishes, each taking the next chunk as it
    comes free (as the pool hands them out), every key costing one unit."""
    free = [0] * slots
    for chunk in chunks:
        heapq.heappush(free, heapq.heappop(free) + len(chunk))
    return max(free)


def test_workers_finish_within_one_program_of_each_other():
    # The last tasks hold single programs, so no worker waits long for another.
    # (Equal chunks of 19 programs, the previous cut of 298 programs for two
    # workers, finish 3 programs after the ideal.)
    for n in (4, 5, 37, 91, 298, 500, 2000):
        for slots in (2, 3, 8):
            assert makespan(chunk_keys(list(range(n)), slots), slots) <= math.ceil(n / slots) + 1, (n, slots)


def test_round_trips_grow_with_the_logarithm_of_the_programs():
    assert len(chunk_keys(list(range(500)), 2)) <= 24
    assert len(chunk_keys(list(range(5000)), 2)) <= len(chunk_keys(list(range(500)), 2)) + 10
    # Fewer programs than workers: one each, so a small racing round is still shared.
    assert [len(c) for c in chunk_keys(list(range(4)), 2)] == [1, 1, 1, 1]


def test_two_workers_give_the_results_of_one(small_config):
    small_experiment = Experiment.from_config(load_config(small_config))
    trees = random_population(make_pset("strict"), 40, 2, 4, random.Random(3))
    keys = list(dict.fromkeys(behaviour_key(t, "strict") for t in trees))
    seeds = [11, 12, 13]
    with LocalPool(small_experiment, 1) as one, LocalPool(small_experiment, 2) as two:
        assert one.evaluate(keys, seeds) == two.evaluate(keys, seeds)
