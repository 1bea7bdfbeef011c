"""The stopping rule (solved = a candidate passes validation) and the validation blocks of records."""

import json
import shutil
from dataclasses import asdict

import pytest

from dogbot.config import load_config
from dogbot.evolve import checkpoint
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import LocalPool
from dogbot.errors import ConfigError
from dogbot.evolve.robustness import best_by_validation, finalists, key_from_json, validation_rank
from dogbot.evolve.run import advance, prepare
from dogbot.experiment import Experiment
from dogbot.programfile import load_program

from ..support.runs import best_record as best
from ..support.runs import run
from .conftest import REPO, write_config
from .test_family import family_config

# FORW drifts right on a 1 m arc: programs pass through this goal in about half
# their episodes, so many reach it in their one evolution trial by luck. The walls
# are 10 m away, and each behaviour walks in a circle under 2 m across, so no sensor
# ever fires and no program can do better than luck. (In a 400 x 240 box, "BACK
# until the rear bar touches, then LEFT" reached the goal in every episode.)
ARC_MAZE = (
    "name: arc\ndescription: goal on the drift arc's edge\nbounds: [2000, 2000]\nwalls: []\n"
    "start: {x: 1000, y: 1000, heading: 0}\ngoal: {x: 1100, y: 975, radius: 25}\n"
)


@pytest.fixture
def arc_config(tmp_path):
    maze = tmp_path / "arc.yaml"
    maze.write_text(ARC_MAZE)
    # Seed 1: screening begins in generation 1 of 5 (the resume test stops there).
    return write_config(tmp_path, maze=str(maze), seed=1, evolution__generations=5, evolution__validation={"trials": 20})


def evolution(config_file) -> Evolution:
    experiment = Experiment.from_config(load_config(config_file))
    return Evolution(experiment, LocalPool(experiment, 1))


def comparable(state) -> dict:
    data = json.loads(json.dumps(asdict(state)))  # as a checkpoint holds it (tuples become lists)
    data.pop("elapsed")
    for row in data["log"]:
        row.pop("elapsed_s")
    return data


def test_lucky_candidates_do_not_end_the_run_and_each_is_screened_once(arc_config):
    ev = evolution(arc_config)
    state = ev.initial_state()
    while not state.finished:
        ev.step(state)
    assert state.finished == "generations"
    assert len(state.validated) >= 3  # candidates were screened ...
    assert not any(v["passed"] for v in state.validated)  # ... and every one failed
    keys = [tuple(v["key"]) for v in state.validated]
    assert len(set(keys)) == len(keys)
    # A verdict is what validation says: a failed screening stops once the rate is out of reach.
    verdict = state.validated[0]
    assert verdict["episodes"] < 20
    assert ev.stopping.screen(state, key_from_json(verdict["key"]), 0) is None


def test_the_stopping_rule_is_deterministic_under_resume(arc_config, tmp_path):
    ev = evolution(arc_config)
    whole = ev.initial_state()
    while not whole.finished:
        ev.step(whole)

    ev = evolution(arc_config)
    part = ev.initial_state()
    while not part.validated:  # stop once screening has begun, with generations left
        ev.step(part)
    assert not part.finished
    checkpoint.save(tmp_path / "checkpoint.json", part)
    resumed = checkpoint.load(tmp_path / "checkpoint.json")
    ev = evolution(arc_config)  # a fresh process would start from nothing but the file
    while not resumed.finished:
        ev.step(resumed)
    assert comparable(resumed) == comparable(whole)


def test_a_run_is_solved_by_a_candidate_that_passes_validation(tmp_path):
    maze = tmp_path / "open.yaml"
    maze.write_text(
        "name: open\ndescription: goal ahead\nbounds: [240, 240]\nwalls: []\n"
        "start: {x: 40, y: 120, heading: 0}\ngoal: {x: 100, y: 114, radius: 25}\n"
    )
    state = run(write_config(tmp_path, maze=str(maze)), tmp_path / "run")
    assert state.finished == "solved"
    block = best(tmp_path / "run")["validation"]
    assert block["passed"] is True and block["successes"] == block["trials"] == 10
    assert state.validated[-1]["passed"] and state.validated[-1]["validation"] == block


def test_best_and_hall_of_fame_carry_validation_blocks(small_config, tmp_path):
    state = run(small_config, tmp_path / "run")
    record = best(tmp_path / "run")
    assert record["schema_version"] == 2
    block = record["validation"]
    assert block["trials"] == 10 and block["stream"] == 2 and block["min_rate"] == 0.9
    assert len(block["interval"]) == 2 and block["mazes"][0]["name"] == "maze1"
    hall = json.loads((tmp_path / "run" / "hall_of_fame.json").read_text())
    assert hall["schema_version"] == 2
    assert all(entry["validation"]["trials"] == 10 for entry in hall["entries"])
    assert state.best["validation"] == block  # kept in the checkpoint: a resume has nothing to redo


def test_old_records_load_with_a_one_line_note(small_config, tmp_path):
    run(small_config, tmp_path / "run")
    record = best(tmp_path / "run")
    record["schema_version"] = 1
    del record["validation"]
    old = tmp_path / "run" / "old.json"
    old.write_text(json.dumps(record))
    loaded = load_program(old)
    assert loaded.note is not None and "\n" not in loaded.note
    assert "schema version 1" in loaded.note and "dogbot validate" in loaded.note
    assert load_program(tmp_path / "run" / "best.json").note is None


def test_best_by_validation_makes_the_best_validated_record_the_best(tmp_path):
    # Runs that never stop on success end unsolved, whatever they find. Seed 2: one whose
    # hall of fame holds a better-validated record than its training best.
    settings = dict(seed=2, maze=str(REPO / "mazes" / "maze3.yaml"), evolution__stop_on_success=False,
                    gp={"population": 40, "parents": 20, "offspring": 40, "elite": 3})
    (tmp_path / "t").mkdir()
    (tmp_path / "v").mkdir()
    by_training = run(write_config(tmp_path / "t", **settings), tmp_path / "t" / "run")
    by_validation = run(write_config(tmp_path / "v", evolution__best_by="validation", **settings), tmp_path / "v" / "run")
    assert by_training.finished == by_validation.finished == "generations" and by_training.solved is None
    # The same search: only the choice of its best differs.
    assert by_training.hall_of_fame == by_validation.hall_of_fame
    ranks = [validation_rank(e["validation"]) for e in by_training.hall_of_fame]
    assert max(ranks) > validation_rank(by_training.best["validation"])  # the rule has a choice to make here
    chosen = by_training.hall_of_fame[ranks.index(max(ranks))]
    assert by_validation.best["program"] == chosen["program"] and "key" not in by_validation.best
    assert best(tmp_path / "v" / "run")["program"] == chosen["program"]
    # A resume of the finished run has nothing to change.
    again = run(None, tmp_path / "v" / "run", resume=tmp_path / "v" / "run")
    assert again.best == by_validation.best


def test_best_by_validation_keeps_a_solved_runs_winner_and_ranks_passing_first():
    state = checkpoint.RunState.__new__(checkpoint.RunState)
    state.finalists = []
    passing = {"passed": True, "min_rate": 0.9, "rate": 0.9, "mazes": [{"rate": 0.9}]}
    failing = {"passed": False, "min_rate": 0.9, "rate": 0.95, "mazes": [{"rate": 0.95}, {"rate": 0.5}]}
    assert validation_rank(passing) > validation_rank(failing)
    state.best, state.solved = {"program": ["FORW"], "validation": passing}, None
    state.hall_of_fame = [{"program": ["LEFT"], "key": ["tokens", "LEFT"], "validation": failing}]
    assert not best_by_validation(state) and state.best["program"] == ["FORW"]
    state.best, state.hall_of_fame[0]["validation"] = {"program": ["FORW"], "validation": failing}, passing
    state.solved = dict(state.best)
    assert not best_by_validation(state)  # a solved run's winner stays
    state.solved = None
    assert best_by_validation(state) and state.best == {"program": ["LEFT"], "validation": passing}
    # A finalist that did better than all of them becomes the best, without its key.
    better = {**passing, "rate": 0.99}
    state.finalists = [{"program": ["RIGHT"], "key": ["tokens", "RIGHT"], "validation": better}]
    assert best_by_validation(state) and state.best == {"program": ["RIGHT"], "validation": better}


def test_finalists_are_the_longest_survivors_of_screening_not_already_in_the_hall_of_fame():
    state = checkpoint.RunState(generation=3, population=[["FORW"]], rng_state=[])
    entry = lambda name: {"program": [name], "text": name, "size": 1, "generation": 0}  # noqa: E731
    verdict = lambda name, generation, episodes, passed=False, kept=True: {  # noqa: E731
        "key": ["tokens", name], "generation": generation, "passed": passed, "episodes": episodes,
        "validation": None, **({"entry": entry(name)} if kept else {})}
    state.validated = [verdict("A", 0, 120), verdict("B", 1, 300), verdict("C", 0, 300), verdict("D", 2, 50),
                       verdict("E", 2, 400, passed=True), verdict("F", 0, 390, kept=False), verdict("G", 1, 280)]
    state.hall_of_fame = [{"key": ["tokens", "G"], "program": ["G"]}]
    # C and B tie on 300 episodes: the earlier generation first. E passed (it would have solved
    # the run), F was screened without its entry, G is in the hall of fame already.
    assert [f["program"] for f in finalists(state, 3)] == [["C"], ["B"], ["A"]]
    assert finalists(state, 3)[0]["key"] == ["tokens", "C"] and "validation" not in finalists(state, 3)[0]
    assert finalists(state, 0) == []


def test_finalists_join_the_ranking_of_best_by_validation_and_resume_unchanged(tmp_path, monkeypatch):
    # A family run that screens and turns candidates away (seed 25); with a hall of fame of one,
    # some drop out of it, as they do from the generalist's 10 (the premises are asserted).
    from dogbot.evolve import loop

    monkeypatch.setattr(loop, "HALL_OF_FAME_SIZE", 1)
    config = family_config(tmp_path, seed=25, evolution={"best_by": "validation", "finalists": 2})
    handle = prepare(config, out=tmp_path / "run")
    advance(handle, 1)
    state = handle.state
    assert state.solved is None and any(not v["passed"] for v in state.validated)
    expected = finalists(state, 2)
    assert [f["key"] for f in state.finalists] == [f["key"] for f in expected] and state.finalists
    assert all(f["validation"]["trials"] == 3 * 3 for f in state.finalists)  # 3 trials in each of 3 test mazes
    pool = [*state.hall_of_fame, *state.finalists]
    assert validation_rank(state.best["validation"]) >= max(validation_rank(r["validation"]) for r in pool)
    before = (tmp_path / "run" / "checkpoint.json").read_text()
    advance(prepare(None, resume=tmp_path / "run"), 1)  # finished: nothing to redo, nothing to change
    assert (tmp_path / "run" / "checkpoint.json").read_text() == before


def test_finalists_take_best_by_validation_and_the_stopping_rule(tmp_path):

    with pytest.raises(ConfigError) as caught:
        load_config(family_config(tmp_path, evolution={"finalists": 2}))
    assert caught.value.message == "finalists: 2 takes best_by: validation, which ranks them (or set finalists: 0)"
    # Without the stopping rule nothing is screened: the key would be accepted and do nothing.
    with pytest.raises(ConfigError) as caught:
        load_config(family_config(tmp_path, evolution={"finalists": 2, "best_by": "validation",
                                                       "stop_on_success": False}))
    assert (caught.value.key, caught.value.message) == (
        "evolution", "finalists: 2 takes stop_on_success: true, whose screening they are chosen from (or set "
        "finalists: 0)")


@pytest.fixture(scope="module")
def family_run(tmp_path_factory):
    """A finished family run with a finalist (seed 25 screens and turns candidates away, and with
    a hall of fame of one some drop out of it); its folder, to copy."""
    from dogbot.evolve import loop

    tmp_path = tmp_path_factory.mktemp("family")
    folder = tmp_path / "run"
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(loop, "HALL_OF_FAME_SIZE", 1)
        advance(prepare(family_config(tmp_path, seed=25, evolution={"finalists": 1, "best_by": "validation"}),
                        out=folder), 1)
    return folder


@pytest.mark.parametrize("damage, key, says", [
    # best.json is rebuilt from an entry's mazes: without them the resume was a KeyError.
    (lambda s: s["best"].pop("mazes"), "best.mazes", "the seeds of the mazes its trials ran in: none, but this "
                                                     "run's generations draw 2"),
    (lambda s: s["hall_of_fame"][0].update(mazes=[1]), "hall_of_fame[0].mazes",
     "the seeds of the mazes its trials ran in: 1, but this run's generations draw 2"),
    (lambda s: s["validated"][0]["entry"].update(mazes=[]), "validated[0].entry.mazes",
     "the seeds of the mazes its trials ran in: 0, but this run's generations draw 2"),
    # best_by: validation ranks blocks on their mazes passed: a cut block would be ranked as whole.
    (lambda s: s["finalists"][0]["validation"]["mazes"].pop(), "finalists[0].validation",
     "2 mazes and 9 episodes, but this run validates in 3 mazes, 3 episodes each"),
    (lambda s: s["hall_of_fame"][0]["validation"].update(trials=4), "hall_of_fame[0].validation",
     "3 mazes and 4 episodes, but this run validates in 3 mazes, 3 episodes each"),
])
def test_a_family_entry_unlike_the_runs_own_is_one_line_on_resume(family_run, tmp_path, damage, key, says):
    folder = tmp_path / "run"
    shutil.copytree(family_run, folder)
    state = json.loads((folder / "checkpoint.json").read_text())
    assert state["finalists"] and state["validated"][0].get("entry") is not None  # the premises
    damage(state)
    (folder / "checkpoint.json").write_text(json.dumps(state))
    with pytest.raises(ConfigError) as caught:
        prepare(None, resume=folder)
    assert str(caught.value) == f"{folder / 'checkpoint.json'}: {key}: {says}"
