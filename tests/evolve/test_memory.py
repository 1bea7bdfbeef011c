"""evolution.memory: a behaviour keeps its trials across generations and is ranked on
all of them; racing bounds count them; runs stay exact under resume and for 1 and 2 workers."""

from __future__ import annotations

import pytest

from dogbot.config import load_config
from dogbot.evolve.loop import Evolution
from dogbot.evolve.memory import Record
from dogbot.evolve.pool import LocalPool
from dogbot.evolve.racing import evaluate_generation
from dogbot.evolve.robustness import key_from_json
from dogbot.evolve.scoring import evaluate_key
from dogbot.experiment import Experiment, episode_seed

from ..support.runs import best_record, log_rows, run
from .conftest import write_config
from .test_family import family_config
from .test_search import ScriptedEvaluator, assert_resumes_exactly, evaluation, trial


def test_a_long_record_outranks_a_short_lucky_one():
    veteran = Record(trials=60, goals=59, fitness_sum=60 * 900.0)
    lucky = Record.of(evaluation(*(trial(1000.0, True) for _ in range(6))))
    assert lucky == Record(trials=6, goals=6, fitness_sum=6000.0)
    assert veteran.rank_key("success") > lucky.rank_key("success")  # 0.968 against 0.875
    assert lucky.rank_key("fitness") > veteran.rank_key("fitness")  # the mean alone: 1000 against 900
    assert Record(2, 1, 10.0) + Record(3, 3, 5.0) == Record(5, 4, 15.0)
    assert Record.from_json(veteran.to_json()) == veteran


def test_racing_counts_the_record_of_earlier_generations(tmp_path):
    """The racing test's c (3 of its first 5) is stopped without a record; with 30 of 30
    before it is surely among the two parents and runs all 6 trials. a (6 of 6 here) with
    0 of 30 before can never reach them (at most 7/38 against d's sure 1/3) and gets no extra trial."""
    path = write_config(tmp_path, evolution__trials=1, evolution__goal_trials=6, evolution__race=True,
                        selection={"rank": "success"}, gp={"population": 5, "parents": 2, "offspring": 5, "elite": 1})
    experiment = Experiment.from_config(load_config(path))
    seeds = [episode_seed(7, 0, t) for t in range(6)]
    outcomes = {"a": [True] * 6, "b": [True] * 6, "c": [True, False, False, True, True, True], "d": [False] * 6}
    priors = {"a": Record(30, 0, -30000.0), "b": Record(), "c": Record(30, 30, 30000.0), "d": Record()}
    scripted = ScriptedEvaluator(outcomes, seeds)
    evaluate_generation(scripted, experiment, list(outcomes), dict.fromkeys(outcomes, 1), 0, priors)
    assert scripted.asked["c"] == 6 and scripted.asked["b"] == 6
    assert scripted.asked["a"] == 1
    without = ScriptedEvaluator(outcomes, seeds)
    evaluate_generation(without, experiment, list(outcomes), dict.fromkeys(outcomes, 1), 0)
    assert without.asked["c"] == 5 and without.asked["a"] == 6


def test_memory_adds_each_generation_to_a_surviving_behaviour(tmp_path):
    """Without racing every program gets its trials in both mazes; a behaviour in both
    generations' populations is remembered with the sum of both generations' trials."""
    path = family_config(tmp_path, evolution={"generations": 3, "memory": True, "stop_on_success": False,
                                              "validation": {"trials": 3, "mazes": 3}})
    config = load_config(path)
    from dogbot.evolve.family import run_experiment

    experiment = run_experiment(config)
    evolution = Evolution(experiment, LocalPool(experiment, 1))
    state = evolution.initial_state()
    evolution.step(state)
    before = {key_from_json(row["key"]): Record.from_json(row) for row in state.memory}
    evolution.step(state)
    after = {key_from_json(row["key"]): Record.from_json(row) for row in state.memory}
    kept = [k for k in after if k in before]
    assert kept, "the elite is carried over, so some behaviour must survive"
    seeds = [episode_seed(config.seed, 1, t) for t in range(config.evolution.trials)]
    second = evolution.generation_experiment(1)
    for key in kept[:3]:
        assert after[key] == before[key] + Record.of(evaluate_key(second, key, seeds))
    new = [k for k in after if k not in before]
    assert all(after[k].trials == len(seeds) * 2 for k in new)  # one generation, two mazes
    # The best entry is ranked on its record, which it keeps.
    assert state.best["record"]["trials"] >= state.best["evaluation"]["trials"].__len__()


def test_memory_changes_which_programs_are_kept(tmp_path):
    on = family_config(tmp_path, evolution={"generations": 3, "memory": True, "stop_on_success": False})
    run(on, tmp_path / "on")
    off = family_config(tmp_path, evolution={"generations": 3, "stop_on_success": False})
    run(off, tmp_path / "off")
    assert log_rows(tmp_path / "on")[0] == log_rows(tmp_path / "off")[0]  # generation 0 has no record yet
    assert log_rows(tmp_path / "on") != log_rows(tmp_path / "off")


@pytest.mark.parametrize("race", [False, True])
def test_a_family_run_with_memory_resumes_exactly(tmp_path, race):
    path = family_config(tmp_path, evolution={"generations": 3, "memory": True, "stop_on_success": False,
                                              "goal_trials": 3, "race": race}, selection={"rank": "success"})
    whole = assert_resumes_exactly(path, tmp_path, generations=3, cut_at=1)
    assert whole.memory and all(row["trials"] >= 2 for row in whole.memory)


def test_a_family_run_with_memory_is_the_same_for_1_and_2_workers(tmp_path):
    path = family_config(tmp_path, evolution={"generations": 3, "memory": True, "goal_trials": 3, "race": True},
                         selection={"rank": "success"})
    one = run(path, tmp_path / "one", workers=1)
    two = run(path, tmp_path / "two", workers=2)
    assert log_rows(tmp_path / "one") == log_rows(tmp_path / "two")
    assert best_record(tmp_path / "one") == best_record(tmp_path / "two")
    assert one.memory == two.memory
