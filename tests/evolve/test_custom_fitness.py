"""A custom fitness (``prepare(..., fitness=)``) scores every episode, in this process and in worker processes."""

import pytest

from dogbot.errors import DogbotError
from dogbot.evolve.backends import make_evaluator
from dogbot.evolve.run import advance, prepare

from ..support.runs import best_record, log_rows
from .conftest import write_config


def steps_taken(result) -> float:  # module level: the workers import it
    """An odd fitness no config can give: the longer the episode, the better."""
    return float(result.time)


def test_a_custom_fitness_ranks_the_run_in_this_process_and_in_workers(tmp_path):
    config = write_config(tmp_path, evolution__generations=1)
    for workers in (1, 2):
        folder = tmp_path / f"workers-{workers}"
        advance(prepare(config, out=folder, fitness=steps_taken), workers)
        best = best_record(folder)
        assert all(t["fitness"] == t["terms"]["Time"] for t in best["trials"]), workers
        assert best["fitness"] == max(float(r["best"]) for r in log_rows(folder))
    assert log_rows(tmp_path / "workers-1") == log_rows(tmp_path / "workers-2")


def test_a_custom_fitness_is_refused_by_the_dask_backend(tmp_path):
    handle = prepare(write_config(tmp_path), out=tmp_path / "run", fitness=steps_taken)
    with pytest.raises(DogbotError, match="a custom fitness runs in the local pool only"):
        make_evaluator(handle.experiment, None, backend="dask", address="tcp://127.0.0.1:1")
