"""End-to-end evolution on a small population: determinism, resume, outputs, stopping."""

import json
import shlex
import signal

import pytest
from click.testing import CliRunner

from dogbot.baseline.run import nominal_budget
from dogbot.cli import main
from dogbot.config import load_config
from dogbot.evolve.run import prepare

from ..support.runs import best_record as best
from ..support.runs import log_rows, run
from ..support.stopping import start_stopped_at
from .conftest import REPO, write_config


def test_run_folder_holds_every_output(tmp_path):
    # Not stopped on success: the folder must hold every generation's outputs whichever
    # gait makes maze 1 easy or hard.
    state = run(write_config(tmp_path, evolution__stop_on_success=False), tmp_path / "run")
    folder = tmp_path / "run"
    for name in ("config.yaml", "maze.yaml", "log.csv", "best.json", "hall_of_fame.json", "checkpoint.json",
                 "fitness.png", "best-path.png"):
        assert (folder / name).stat().st_size > 0, name
    rows = log_rows(folder)
    assert [int(r["generation"]) for r in rows] == list(range(5))
    assert state.finished == "generations"
    record = best(folder)
    assert record["format"] == "dogbot-program" and record["schema_version"] == 2
    assert set(record["terms"]) == {"isGoal", "minDistance", "hasObstacle", "iskilled", "Time"}
    assert record["maze"]["file"] == "maze.yaml" and len(record["maze"]["sha256"]) == 64
    hall = json.loads((folder / "hall_of_fame.json").read_text())["entries"]
    fitness = [e["fitness"] for e in hall]
    assert fitness == sorted(fitness, reverse=True) and 1 < len(hall) <= 10
    assert len({tuple(e["program"]) for e in hall}) == len(hall)
    # Generation 0 is the initial population; later ones are the bred offspring.
    assert int(rows[0]["evaluations"]) + int(rows[0]["cache_hits"]) == 16
    assert int(rows[1]["evaluations"]) + int(rows[1]["cache_hits"]) == 24


@pytest.mark.parametrize("typing", ["strict", "loose"])
def test_same_seed_same_run_for_any_number_of_workers(tmp_path, typing):
    config = write_config(tmp_path, gp__typing=typing)
    run(config, tmp_path / "one", workers=1)
    run(config, tmp_path / "two", workers=2)
    assert best(tmp_path / "one")["typing"] == typing
    assert log_rows(tmp_path / "one") == log_rows(tmp_path / "two")
    assert best(tmp_path / "one") == best(tmp_path / "two")


def test_other_seed_other_run(small_config, tmp_path):
    run(small_config, tmp_path / "a")
    run(small_config, tmp_path / "b", seed=8)
    assert log_rows(tmp_path / "a") != log_rows(tmp_path / "b")


def test_run_killed_with_sigkill_resumes_to_the_same_result(tmp_path):
    config = write_config(tmp_path, evolution__generations=8)
    run(config, tmp_path / "whole")
    folder = tmp_path / "killed"
    proc = start_stopped_at(["evolve", str(config), "--out", str(folder), "--workers", "1", "--quiet"], 3, "SIGKILL")
    proc.communicate(timeout=300)
    assert proc.returncode == -signal.SIGKILL
    state = json.loads((folder / "checkpoint.json").read_text())
    assert state["generation"] == 3 and not state["finished"]
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "--workers", "2", "--quiet"])
    assert result.exit_code == 0, result.output
    assert log_rows(folder) == log_rows(tmp_path / "whole")
    assert best(folder) == best(tmp_path / "whole")


def test_ctrl_c_saves_checkpoint_and_exits_130(tmp_path):
    # Never solved (a validated candidate would end the run), so the run is still going when interrupted.
    config = write_config(tmp_path, evolution__generations=200, evolution__stop_on_success=False)
    folder = tmp_path / "run"
    proc = start_stopped_at(["evolve", str(config), "--out", str(folder), "--workers", "1", "--quiet"], 2, "SIGINT")
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert f"Resume with: dogbot evolve --resume {folder}" in err
    state = json.loads((folder / "checkpoint.json").read_text())
    # The signal came while generation 2's outputs were written: that work is kept.
    assert state["generation"] >= 2 and not state["finished"]


def test_a_program_that_reaches_the_goal_ends_the_run(tmp_path):
    # An open maze with the goal straight ahead: FORW alone gets there.
    maze = tmp_path / "open.yaml"
    maze.write_text(
        "name: open\ndescription: goal ahead\nbounds: [240, 240]\nwalls: []\n"
        "start: {x: 40, y: 120, heading: 0}\ngoal: {x: 100, y: 114, radius: 25}\n"
    )
    config = write_config(tmp_path, maze=str(maze), evolution__confirm_trials=3)
    state = run(config, tmp_path / "run")
    assert state.finished == "solved"
    record = best(tmp_path / "run")
    assert record["terms"]["isGoal"] is True
    assert record["confirmation"] == {"trials": 3, "reached_goal": 3}
    assert state.log[-1]["reached_goal"] >= 1


def test_staged_evolution_seeds_the_initial_population(small_config, tmp_path):
    run(small_config, tmp_path / "first")
    hall = json.loads((tmp_path / "first" / "hall_of_fame.json").read_text())["entries"]
    staged = write_config(tmp_path, init__seed_from=[str(tmp_path / "first" / "hall_of_fame.json")])
    handle = prepare(staged, out=tmp_path / "staged")
    assert handle.state.population[: len(hall)] == [e["program"] for e in hall]
    assert len(handle.state.population) == 16


@pytest.mark.parametrize(
    "mangle, message",
    [
        (lambda r: r.update(schema_version=9), "schema_version: unsupported version 9, expected 2"),
        (lambda r: r["program"].__setitem__(1, "EVAL"), "program[1]: unknown token 'EVAL'"),
        (lambda r: r.update(typing="loose"), "typing: a loose program cannot seed a strict run"),
    ],
)
def test_bad_seed_files_are_one_line_errors(small_config, tmp_path, mangle, message):
    run(small_config, tmp_path / "first")
    record = best(tmp_path / "first")
    mangle(record)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(record))
    staged = write_config(tmp_path, init__seed_from=[str(bad)])
    result = CliRunner().invoke(main, ["evolve", str(staged), "--out", str(tmp_path / "x"), "--quiet"])
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {bad}: ")
    assert message in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_truncated_seed_file_is_one_line_error(small_config, tmp_path):
    run(small_config, tmp_path / "first")
    text = (tmp_path / "first" / "best.json").read_text()
    bad = tmp_path / "cut.json"
    bad.write_text(text[: len(text) // 2])
    staged = write_config(tmp_path, init__seed_from=[str(bad)])
    result = CliRunner().invoke(main, ["evolve", str(staged), "--out", str(tmp_path / "x"), "--quiet"])
    assert result.exit_code == 1
    assert "not valid JSON (truncated?)" in result.output and "Traceback" not in result.output


def test_a_run_stopped_after_its_final_checkpoint_is_repaired_on_resume(small_config, tmp_path):
    run(small_config, tmp_path / "whole")
    folder = tmp_path / "cut"
    run(small_config, folder)
    # As if killed right after the final checkpoint: the derived files are stale or missing.
    for name in ("best.json", "hall_of_fame.json", "fitness.png", "best-path.png"):
        (folder / name).unlink()
    (folder / "log.csv").write_text("generation\n")
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "--quiet"])
    assert result.exit_code == 0, result.output
    assert log_rows(folder) == log_rows(tmp_path / "whole")
    assert best(folder) == best(tmp_path / "whole")
    assert (folder / "fitness.png").exists() and (folder / "best-path.png").exists()


def test_a_run_stopped_before_its_first_checkpoint_resumes(small_config, tmp_path):
    run(small_config, tmp_path / "whole")
    folder = tmp_path / "early"
    prepare(small_config, out=folder)
    (folder / "checkpoint.json").unlink()  # killed between config.yaml and the first checkpoint
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "--quiet", "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert log_rows(folder) == log_rows(tmp_path / "whole")


def test_resume_with_more_generations_is_remembered(tmp_path):
    config = write_config(tmp_path, evolution__generations=5, evolution__stop_on_success=False)
    run(config, tmp_path / "whole")
    folder = tmp_path / "grown"
    handle = prepare(config, out=folder, generations=3)
    evolution_steps = 2
    from dogbot.evolve.loop import Evolution
    from dogbot.evolve.pool import LocalPool

    evolution = Evolution(handle.experiment, LocalPool(handle.experiment, 1))
    for _ in range(evolution_steps):  # stopped after two generations of three
        evolution.step(handle.state)
    handle.folder.save(handle.state, handle.config, handle.experiment.maze)
    prepare(None, resume=folder, generations=5)  # asked for more, then stopped again at once
    assert "generations: 5" in (folder / "config.yaml").read_text()
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "--quiet"])
    assert result.exit_code == 0, result.output
    assert log_rows(folder) == log_rows(tmp_path / "whole")


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("rng_state", [3, [1, 2], None], "rng_state: not a random.Random state"),
        ("generation", "3", "generation: expected an integer, got a string ('3')"),
        ("log", [5], "log[0]: expected a mapping, got an integer (5)"),
        ("population", [["FORW"], ["FOO"]], "population[1][0]: unknown token 'FOO'"),
        ("log", [{"generation": 0, "evaluations": 1, "cache_hits": 0, "best": float("nan"), "mean": 0.0,
                  "median": 0.0, "reached_goal": 0, "mean_size": 1.0, "max_size": 1, "elapsed_s": 0.0}],
         "log[0].best: "),
    ],
)
def test_a_damaged_checkpoint_is_one_line(small_config, tmp_path, field, value, message):
    folder = tmp_path / "run"
    prepare(small_config, out=folder)
    state = json.loads((folder / "checkpoint.json").read_text())
    state[field] = value
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), "--quiet", "--workers", "1"])
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {folder / 'checkpoint.json'}: ") and message in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_resume_refuses_options_that_would_change_the_run(small_config, tmp_path):
    folder = tmp_path / "run"
    prepare(small_config, out=folder)
    for extra in (["--seed", "3"], ["--set", "gp.offspring=9"], ["--out", str(tmp_path / "x")]):
        result = CliRunner().invoke(main, ["evolve", "--resume", str(folder), *extra])
        assert result.exit_code == 2, extra


def test_bad_set_value_is_a_usage_error(small_config, tmp_path):
    result = CliRunner().invoke(main, ["evolve", str(small_config), "--set", "gp=[1", "--out", str(tmp_path / "r")])
    assert result.exit_code == 2
    assert result.output.startswith("Error: --set: gp: ") and "Traceback" not in result.output


def test_evolve_ends_with_the_commands_that_look_at_its_best_program(small_config, tmp_path):
    folder = tmp_path / "my run"  # a space: the printed commands must still run as given
    result = CliRunner().invoke(main, ["evolve", str(small_config), "--out", str(folder), "--quiet", "--workers", "1"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    hint = next(i for i, line in enumerate(lines) if line.startswith("next: "))
    commands = [shlex.split(line.removeprefix("next: ").split("    (")[0]) for line in lines[hint:hint + 2]]
    assert [c[:2] for c in commands] == [["dogbot", "replay"], ["dogbot", "validate"]]
    assert all(c[2] == str(folder / "best.json") for c in commands)
    replayed = CliRunner().invoke(main, commands[0][1:])
    assert replayed.exit_code == 0 and "reproduces" in replayed.output, replayed.output
    validated = CliRunner().invoke(main, [*commands[1][1:], "--trials", "3"])
    assert validated.exit_code == 0 and "maze1: " in validated.output, validated.output


def test_the_nominal_episode_budget_is_what_a_run_without_stop_or_cache_spends(tmp_path):
    # The baselines' default budget and the report's "episode budget" column: a trial
    # seed runs in every maze, so two mazes ask for twice the episodes of one (a cache
    # hit is an episode asked for and not run).
    mazes = [str(REPO / "mazes" / name) for name in ("maze1.yaml", "maze2.yaml")]
    config = write_config(tmp_path, maze=mazes, evolution__generations=2, evolution__trials=2,
                          evolution__stop_on_success=False)
    run(config, tmp_path / "run")
    asked = sum(int(row["evaluations"]) + int(row["cache_hits"]) for row in log_rows(tmp_path / "run"))
    assert asked == nominal_budget(load_config(config)) == (16 + 2 * 24) * 2 * 2
