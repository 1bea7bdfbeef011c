"""Maze families: disjoint seed ranges, per-generation draws shared by every program,
exact resumes, the same run for 1 and 2 workers, random search, and validate --family."""

from __future__ import annotations

import json

import pytest
import yaml
from click.testing import CliRunner

from dogbot.baseline.run import nominal_budget
from dogbot.cli import main
from dogbot.config import parse_config, load_config
from dogbot.errors import ConfigError, UsageError
from dogbot.evolve.family import generation_seeds, kept, probe, held_out_seeds
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import LocalPool
from dogbot.evolve.validate_command import validate_command
from dogbot.experiment import Experiment

from ..support.runs import best_record, log_rows, run
from .test_search import assert_resumes_exactly

FAMILY = {"cols": [3, 4], "rows": 3, "train": [0, 9999], "test": [10000, 19999], "per_generation": 2}
SMALL = {
    "seed": 4,
    "maze": FAMILY,
    "episode": {"max_steps": 150, "steps_per_metre": 40},
    "gp": {"population": 14, "parents": 10, "offspring": 18, "elite": 2},
    "evolution": {"generations": 3, "validation": {"trials": 3, "mazes": 3}},
}


def family_config(tmp_path, **sections) -> str:
    data = json.loads(json.dumps(SMALL))
    for key, value in sections.items():
        data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
    path = tmp_path / "family.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "train, test, message",
    [([0, 99], [50, 149], "maze.test: seeds 50-149 overlap maze.train (0-99)"),
     ([100, 199], [0, 100], "maze.test: seeds 0-100 overlap maze.train (100-199)"),
     ([0, 99], [99, 99], "maze.test: seeds 99-99 overlap maze.train (0-99)"),
     ([5, 1], [10, 20], "maze.train: [5, 1]: the first is larger than the last")],
)
def test_overlapping_or_reversed_ranges_are_one_line_naming_the_key(tmp_path, train, test, message):
    path = family_config(tmp_path, maze={**FAMILY, "train": train, "test": test})
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert str(caught.value).startswith(f"{path}: {message}") and "\n" not in str(caught.value)


def test_a_size_range_whose_smallest_grid_is_no_maze_is_refused(tmp_path):
    path = family_config(tmp_path, maze={**FAMILY, "cols": [1, 2], "rows": 1})
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert str(caught.value) == f"{path}: maze: cols: a maze needs at least two cells (1 x 1 can be drawn)"


def test_draws_come_from_their_ranges_and_depend_on_seed_and_generation_only(tmp_path):
    config = load_config(family_config(tmp_path))
    first = generation_seeds(config, 0)
    assert len(set(first)) == 2 and all(0 <= s <= 9999 for s in first)
    assert generation_seeds(config, 0) == first != generation_seeds(config, 1)
    other_gp = config.model_copy(update={"gp": config.gp.model_copy(update={"offspring": 30})})
    assert generation_seeds(other_gp, 0) == first  # nothing but the run seed and the generation
    assert generation_seeds(config.model_copy(update={"seed": 5}), 0) != first
    # No filter: the test range in order, its test layouts only, each layout once.
    family, expected, layouts = config.family, [], set()
    for seed in range(10000, 20000):
        if family.split_of(seed) == "test" and family.layout_key(seed) not in layouts:
            expected.append(seed)
            layouts.add(family.layout_key(seed))
        if len(expected) == 5:
            break
    assert held_out_seeds(config, 3) == expected[:3]
    assert held_out_seeds(config, 2, skip=3) == expected[3:]  # after the mazes a gate chose on


def test_no_layout_is_both_trained_on_and_tested_on(tmp_path):
    """Seeds in disjoint ranges are not enough: a 3 x 3 grid has a few dozen layouts, so the train
    range holds every test layout many times. The split goes by layout, and no test maze repeats."""
    config = load_config(family_config(tmp_path))
    family = config.family
    trained = {family.layout_key(s) for g in range(60) for s in generation_seeds(config, g)}
    tested = [family.layout_key(s) for s in held_out_seeds(config, 40)]
    assert len(set(tested)) == 40 and not trained & set(tested)
    assert all(family.split_of(s) == "train" for g in range(60) for s in generation_seeds(config, g))
    # Under the seed ranges alone a test layout would come back in training: the split is what keeps it out.
    three = [s for s in range(10000) if family.parameters(s).cols == 3]
    test_layouts = {family.layout_key(s) for s in held_out_seeds(config, 40)}
    assert any(family.layout_key(s) in test_layouts for s in three)
    # A smaller share's test layouts are some of the larger's: still none trained on.
    smaller = family.model_copy(update={"test_share": 0.1})
    assert all(family.split_of(s) == "test" for s in range(10000, 10400) if smaller.split_of(s) == "test")


def test_a_family_stored_before_the_layout_split_keeps_the_seed_split(tmp_path):
    """A run folder's (or record's) family without test_share was made under the seed split: it
    resumes and validates with those draws, and is not grouped with runs of the new split."""
    config = load_config(family_config(tmp_path))
    stored = config.to_dict()
    stored["maze"].pop("test_share")  # as dogbot wrote it before the split by layout (with its drawn)
    old = parse_config(stored, "config.yaml")
    assert old.family.test_share is None and config.family.test_share == 0.25
    assert held_out_seeds(old, 3) == [10000, 10001, 10002]  # the test range in order, as those runs had it
    assert all(0 <= s <= 9999 for g in range(5) for s in generation_seeds(old, g))
    assert generation_seeds(old, 0) != generation_seeds(config, 0) or held_out_seeds(old, 3) != held_out_seeds(config, 3)
    written = dict(stored["maze"])
    written.pop("drawn")  # a family a user writes has no drawn: the new split
    assert parse_config({**stored, "maze": written}, "config.yaml").family.test_share == 0.25


def test_too_few_distinct_layouts_says_so(tmp_path):
    tiny = {"cols": 2, "rows": 2, "train": [0, 9999], "test": [10000, 19999], "per_generation": 2}
    config = load_config(family_config(tmp_path, maze=tiny, evolution={"validation": {"trials": 3, "mazes": 20}}))
    with pytest.raises(ConfigError) as caught:
        held_out_seeds(config, 20)
    assert caught.value.key == "maze.test" and caught.value.message.startswith("the family gives only ")
    assert "distinct test layouts in 4000 seeds tried, 20 are needed: use larger grids" in caught.value.message
    assert "solvable" not in caught.value.message  # no filter to relax


@pytest.mark.parametrize("command", ["evolve", "sweep", "baseline"])
@pytest.mark.parametrize("where", ["file", "--set"])
def test_a_test_range_too_small_for_the_validation_is_refused_before_the_run(tmp_path, command, where):
    # The test mazes are drawn only when a candidate or the run's end needs them: unchecked, a
    # too-small range failed after the whole evolution (or a baseline's training), and the
    # folder's resume every time.
    small = {"test": [10000, 10003]}
    config = family_config(tmp_path, maze={**FAMILY, **small}) if where == "file" else family_config(tmp_path)
    given = [] if where == "file" else ["--set", "maze.test=[10000, 10003]"]
    out = tmp_path / "out"
    args = {"evolve": ["evolve", str(config), "--out", str(out), "-q"],
            "sweep": ["sweep", str(config), "--seeds", "0-1", "--out", str(out), "-q"],
            "baseline": ["baseline", "random", str(config), "--episodes", "60", "--out", str(out), "-q"]}[command]
    result = CliRunner().invoke(main, [*args, *given])
    assert result.exit_code == 1, result.output
    blamed = config if where == "file" else "--set"
    assert result.output == (f"Error: {blamed}: maze.test: the family gives only 0 distinct test layouts in 4 seeds "
                             "tried, 3 are needed: use larger grids (few layouts are small ones), or change "
                             "maze.test_share\n")
    assert not out.exists()


def test_advancing_the_same_handle_after_a_ctrl_c_equals_an_uninterrupted_run(tmp_path, monkeypatch):
    # In Python a Ctrl-C can land mid-generation, after step has changed the state in place
    # (memory, hall of fame, best): going on with the same handle must not count it twice.
    from dogbot.evolve import robustness
    from dogbot.evolve.run import advance, prepare

    config = family_config(tmp_path, seed=25, evolution={"memory": True})  # seed 25 screens candidates
    whole = prepare(config, out=tmp_path / "whole")
    advance(whole, 1)
    assert whole.state.validated  # the premise: there is a screening to interrupt
    real_screen, screens = robustness.screen, []

    def screen_with_ctrl_c(*args, **kwargs):  # type: ignore[no-untyped-def]
        screens.append(1)
        if len(screens) == 1:
            raise KeyboardInterrupt  # where Python's own Ctrl-C handler may raise it
        return real_screen(*args, **kwargs)

    monkeypatch.setattr(robustness, "screen", screen_with_ctrl_c)
    cut = prepare(config, out=tmp_path / "cut")
    with pytest.raises(KeyboardInterrupt):
        advance(cut, 1)
    assert not cut.state.finished  # stopped mid-run, at a screening
    advance(cut, 1)
    for name in ("checkpoint.json", "best.json", "hall_of_fame.json"):
        stored = [json.loads((tmp_path / run / name).read_text()) for run in ("whole", "cut")]
        for data in stored:  # everything but the timings
            data.pop("elapsed", None)
            for row in data.get("log", []):
                row.pop("elapsed_s")
        assert stored[0] == stored[1], name


def test_every_program_of_a_generation_meets_the_same_mazes(tmp_path):
    config = load_config(family_config(tmp_path))
    experiment = Experiment.from_config(config.with_drawn(generation_seeds(config, 0)))
    evolution = Evolution(experiment, LocalPool(experiment, 1))
    state = evolution.initial_state()
    evolution.step(state)
    seen = {(t["maze"], t["seed"]) for e in state.hall_of_fame for t in e["evaluation"]["trials"]}
    assert {m for m, _ in seen} == {0, 1}
    assert all(e["mazes"] == generation_seeds(config, 0) for e in state.hall_of_fame)
    second = evolution.generation_experiment(1)
    assert [m.name for m in second.mazes] == [config.family.maze(s).name for s in generation_seeds(config, 1)]


def test_a_family_run_is_the_same_for_1_and_2_workers_and_its_records_replay(tmp_path):
    path = family_config(tmp_path)
    run(path, tmp_path / "one", workers=1)
    run(path, tmp_path / "two", workers=2)
    assert log_rows(tmp_path / "one") == log_rows(tmp_path / "two")
    record = best_record(tmp_path / "one")
    assert record == best_record(tmp_path / "two")
    assert record["maze"]["seeds"] == record["config"]["maze"]["drawn"] and len(record["maze"]["seeds"]) == 2
    family = record["validation"]["family"]
    assert family["mazes"] == 3 and [m["name"] for m in record["validation"]["mazes"]] == [
        load_config(path).family.maze(s).name for s in held_out_seeds(load_config(path), 3)]
    replayed = CliRunner().invoke(main, ["replay", str(tmp_path / "one" / "best.json")])
    assert replayed.exit_code == 0, replayed.output
    assert "reproduces the stored episode fitness" in replayed.output


@pytest.mark.parametrize("method", ["truncation", "random"])
def test_family_and_random_search_resume_exactly(tmp_path, method):
    path = family_config(tmp_path, selection={"method": method}, evolution={"stop_on_success": False})
    whole = assert_resumes_exactly(path, tmp_path, generations=3, cut_at=1)
    if method == "random":
        # Fresh programs each generation: GP's budget, 18 offspring in 2 mazes, nothing bred.
        assert [row["evaluations"] + row["cache_hits"] for row in whole.log][1:] == [36, 36]


def test_random_search_draws_fresh_programs_and_keeps_the_best(tmp_path):
    path = family_config(tmp_path, selection={"method": "random"}, evolution={"stop_on_success": False})
    experiment = Experiment.from_config(load_config(path).with_drawn([1, 2]))
    evolution = Evolution(experiment, LocalPool(experiment, 1))
    state = evolution.initial_state()
    populations = []
    bests = []
    for _ in range(3):
        populations.append(state.population)
        evolution.step(state)
        bests.append(state.best["evaluation"]["fitness"])
    assert bests == sorted(bests)  # the best so far never gets worse
    assert populations[1] != populations[2]
    assert not set(map(tuple, populations[1])) & set(map(tuple, populations[0][:2]))  # no elite carried over


def test_validate_family_is_the_same_for_1_and_2_workers(tmp_path):
    path = family_config(tmp_path)
    run(path, tmp_path / "run", workers=1)
    best = str(tmp_path / "run" / "best.json")
    one, two = [], []
    first = validate_command(best, trials=2, test_mazes=4, workers=1, echo=one.append)
    second = validate_command(best, trials=2, test_mazes=4, workers=2, echo=two.append)
    assert one == two and first.successes == second.successes
    assert len(first.mazes) == 4
    assert any(line.startswith("passes in ") and "test mazes" in line for line in one)
    # Its own family by default, and another program's (file-maze) record under --family.
    own = []
    validate_command(best, echo=own.append)
    assert own[-1].startswith("reproduces the record's validation (")


def test_a_family_program_validates_in_the_mazes_given_and_not_in_test_mazes_that_it_trained_on(tmp_path):
    path = family_config(tmp_path)
    run(path, tmp_path / "run", workers=1)
    best = str(tmp_path / "run" / "best.json")
    lines: list[str] = []
    result = validate_command(best, mazes=["maze1"], trials=2, echo=lines.append)
    assert [m.name for m in result.mazes] == ["maze1"] and lines[1].startswith("maze1: ")
    # A family config whose test seeds are this program's training seeds, in the same geometry.
    overlapping = tmp_path / "other"
    overlapping.mkdir()
    other = family_config(overlapping, maze={**FAMILY, "train": [20000, 29999], "test": [0, 99]})
    with pytest.raises(ConfigError) as caught:
        validate_command(best, family=str(other), trials=2)
    assert str(caught.value) == (f"{other}: maze.test: test seeds 0-99 overlap the seeds 0-9999 the program was "
                                 "trained on (the same generator, so the same mazes): they are not unseen")
    # One whose seeds do not overlap, but which splits the layouts otherwise: some of its test layouts are
    # ones the program's family trains on.
    resplit = tmp_path / "resplit"
    resplit.mkdir()
    other = family_config(resplit, maze={**FAMILY, "train": [20000, 29999], "test": [30000, 39999], "test_share": 0.5})
    with pytest.raises(ConfigError) as caught:
        validate_command(best, family=str(other), trials=2)
    assert str(caught.value) == (f"{other}: maze.test_share: 0.5 splits the layouts otherwise than the 0.25 the "
                                 "program was trained with: some of these test layouts may be ones it trained on")


def test_validate_family_takes_a_family_config_for_a_file_maze_program(tmp_path, small_config):
    run(small_config, tmp_path / "maze1", workers=1)
    lines = []
    result = validate_command(str(tmp_path / "maze1" / "best.json"), family=str(family_config(tmp_path)), trials=2,
                              test_mazes=2, echo=lines.append)
    config = load_config(family_config(tmp_path))
    assert [m.name for m in result.mazes] == [config.family.maze(s).name for s in held_out_seeds(config, 2)]
    later = validate_command(str(tmp_path / "maze1" / "best.json"), family=str(family_config(tmp_path)), trials=2,
                             test_mazes=1, skip_mazes=1, echo=lines.append)
    assert [m.name for m in later.mazes] == [result.mazes[1].name]
    assert any("in 1 test mazes after the first 1 (" in line for line in lines)
    with pytest.raises(UsageError, match="give --family CONFIG"):
        validate_command(str(tmp_path / "maze1" / "best.json"), skip_mazes=1, echo=lines.append)
    with pytest.raises(ConfigError, match="not a maze family config"):
        validate_command(str(tmp_path / "maze1" / "best.json"), family=str(small_config), echo=lines.append)


def test_solvable_filter_keeps_what_a_reference_program_solves(tmp_path):
    path = family_config(tmp_path, maze={**FAMILY, "solvable": {"programs": ["wall_follower"], "trials": 2, "min_rate": 0.5}},
                         episode={"max_steps": 400, "steps_per_metre": 80})
    config = load_config(path)
    family, candidates, layouts = config.family, [], set()
    for seed in range(10000, 20000):  # the test layouts in order, each once, as the test mazes go
        if len(candidates) < 8 and family.split_of(seed) == "test" and family.layout_key(seed) not in layouts:
            candidates.append(seed)
            layouts.add(family.layout_key(seed))
    verdicts = [probe(config, seed) for seed in candidates]
    assert all(v.kept == (v.rates["wall_follower"] >= 0.5) for v in verdicts)
    assert sum(v.kept for v in verdicts) >= 3
    chosen = held_out_seeds(config, 3)
    assert chosen == [v.seed for v in verdicts if v.kept][:3]
    assert all(kept(config, s) for s in generation_seeds(config, 0))


def test_report_puts_gp_and_random_search_side_by_side(tmp_path):
    path = family_config(tmp_path)
    run(path, tmp_path / "runs" / "gp", workers=1)
    run(path, tmp_path / "runs" / "random", workers=1, overrides={"selection.method": "random"})
    out = tmp_path / "report.md"
    result = CliRunner().invoke(main, ["report", str(tmp_path / "runs"), "--out", str(out)])
    assert result.exit_code == 0, result.output
    import csv

    rows = {row["config"]: row for row in csv.DictReader(open(out.with_suffix(".csv")))}
    gp, rs = rows['family [selection.method="truncation"]'], rows['family [selection.method="random"]']
    assert (gp["search"], rs["search"]) == ("GP", "random search")
    for row, folder in ((gp, "gp"), (rs, "random")):
        share = best_record(tmp_path / "runs" / folder)["validation"]["family"]["share"]
        assert float(row["median_test_maze_share"]) == pytest.approx(share)
    lines = out.read_text().splitlines()
    assert [i for i, line in enumerate(lines) if line.startswith("| family [")] == [
        i for i, line in enumerate(lines) if "| GP |" in line or "| random search |" in line]


def test_the_nominal_episode_budget_counts_every_maze_of_a_generations_draw(tmp_path):
    path = family_config(tmp_path, evolution={**SMALL["evolution"], "generations": 1, "trials": 1,
                                              "stop_on_success": False})
    run(path, tmp_path / "run")
    asked = sum(int(row["evaluations"]) + int(row["cache_hits"]) for row in log_rows(tmp_path / "run"))
    assert asked == nominal_budget(load_config(path)) == (14 + 18) * 1 * 2


def test_a_filter_may_name_every_named_reference_program_and_no_other():
    from typing import get_args

    from dogbot.evolve.reference import NAMED_PROGRAMS
    from dogbot.maze.family import DEFAULT_FILTER, ReferenceName

    assert set(get_args(ReferenceName)) == set(NAMED_PROGRAMS)
    assert set(DEFAULT_FILTER) <= set(NAMED_PROGRAMS)
