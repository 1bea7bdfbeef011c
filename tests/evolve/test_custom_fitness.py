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


def fewest_steps(result) -> float:
    return -float(result.time)


def test_a_custom_fitness_run_resumes_only_with_that_fitness(tmp_path):
    """The folder names the function: the CLI (which knows only the config's fitness) and a
    different function are refused in one line, the same function goes on."""
    from click.testing import CliRunner

    from dogbot.cli import main

    folder = tmp_path / "run"
    prepare(write_config(tmp_path, evolution__generations=1), out=folder, fitness=steps_taken)
    name = f"{__name__}.steps_taken"
    assert (folder / "fitness.txt").read_text() == name + "\n"
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "-q"])
    assert result.exit_code == 1
    assert result.output == (f"Error: {folder}: fitness: this run was started with the custom fitness {name}; "
                             "resume it from Python with prepare(resume=..., fitness=steps_taken)\n")
    with pytest.raises(DogbotError, match=f"started with the custom fitness {name}, not {__name__}.fewest_steps"):
        prepare(None, resume=folder, fitness=fewest_steps)
    advance(prepare(None, resume=folder, fitness=steps_taken), 1)
    assert all(t["fitness"] == t["terms"]["Time"] for t in best_record(folder)["trials"])


def test_a_run_with_the_config_fitness_refuses_a_custom_one_on_resume(tmp_path):
    folder = tmp_path / "run"
    prepare(write_config(tmp_path, evolution__generations=1), out=folder)
    assert not (folder / "fitness.txt").exists()
    with pytest.raises(DogbotError, match="started with the config's fitness; resume it without fitness="):
        prepare(None, resume=folder, fitness=steps_taken)
