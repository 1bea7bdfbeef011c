"""What a user gets wrong when starting or resuming a run: one line each, and nothing left behind."""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.sim.gait import SHIPPED_GAIT

from .conftest import write_config

QUICK = ["--set", "gp.population=8", "--set", "gp.parents=6", "--set", "gp.offspring=8", "--set", "gp.elite=2"]


def _evolve(*args: str):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(main, ["evolve", *args])


@pytest.mark.parametrize("setting, line", [
    ("gp.population=1000000000", "Error: --set: gp.population: must be less than or equal to 100000, got an integer (1000000000)"),
    ("gp.offspring=1e9", "Error: --set: gp.offspring: expected an integer, got a string ('1e9'): YAML reads 1e9 as text; "
                         "write 1000000000"),
    ("evolution.trials=5000", "Error: --set: evolution.trials: must be less than or equal to 1000, got an integer (5000)"),
    ("gp.nonsense=3", "Error: --set: gp.nonsense: unknown key"),
])
def test_sizes_are_bounded_and_set_values_blame_set(small_config: Path, tmp_path: Path, setting: str, line: str) -> None:
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), "--set", setting)
    assert result.exit_code == 1
    assert result.output == line + "\n"
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("how", ["--set", "file"])
def test_one_gait_value_changes_that_value_and_keeps_the_others(tmp_path: Path, how: str) -> None:
    """A section given in part is merged over its defaults, from --set as from the file."""
    if how == "--set":
        config, extra = write_config(tmp_path), ["--set", "robot.gait.FORW.turn=-0.16"]
    else:
        config, extra = write_config(tmp_path, robot__gait__FORW={"turn": -0.16}), []
    folder = tmp_path / "run"
    result = _evolve(str(config), "--out", str(folder), "--generations", "0", "--workers", "1", "-q", *QUICK, *extra)
    assert result.exit_code == 0, result.output
    stored = yaml.safe_load((folder / "config.yaml").read_text())["robot"]["gait"]
    assert stored["FORW"] == {**dataclasses.asdict(SHIPPED_GAIT.motions["FORW"]), "turn": -0.16}
    assert {name: stored[name] for name in ("BACK", "LEFT", "RIGHT")} == {
        name: dataclasses.asdict(SHIPPED_GAIT.motions[name]) for name in ("BACK", "LEFT", "RIGHT")}


@pytest.mark.parametrize("flag", [["--generations", "0"], ["--seed", "3"]])
def test_a_bad_set_value_is_refused_even_when_a_flag_replaces_it(small_config: Path, tmp_path: Path,
                                                                  flag: list[str]) -> None:
    key = "evolution.generations" if flag[0] == "--generations" else "seed"
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), *flag, "--set", f"{key}=abc")
    assert result.exit_code == 1
    assert result.output == f"Error: --set: {key}: expected an integer, got a string ('abc')\n"
    assert not (tmp_path / "run").exists()


def test_generations_beyond_the_limit_are_a_usage_error(small_config: Path, tmp_path: Path) -> None:
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), "--generations", "1000000000")
    assert result.exit_code == 2 and "1000000000 is not in the range 0<=x<=100000" in result.output


def _finished_run(small_config: Path, folder: Path) -> dict:
    """A run of generation 0 alone in ``folder``; its checkpoint, to edit."""
    assert _evolve(str(small_config), "--out", str(folder), "--generations", "0", "--workers", "1", "-q", *QUICK).exit_code == 0
    return json.loads((folder / "checkpoint.json").read_text())


def test_a_lower_generation_limit_on_resume_is_refused(small_config: Path, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    state = _finished_run(small_config, folder)
    # As if stopped after evaluating 0-2 with a limit of 4.
    state.update(finished="", generation=3, log=[{**state["log"][0], "generation": g} for g in range(3)])
    (folder / "checkpoint.json").write_text(json.dumps(state))
    _refused_keeping_the_config(folder, "2", "Error: --generations: this run has evaluated generations 0-2 and bred "
                                             "generation 3; give 3 or more")


@pytest.mark.parametrize("damage, says", [
    # A counter set back: the resume appended generations 0-3 again to a log of 0-2.
    (lambda s: s.update(finished="", generation=0),
     "log: 3 rows, but a run at generation 0 has logged 0 (still running) or 1 (finished)"),
    (lambda s: s.update(generation=9), "log: 3 rows, but a run at generation 9 has logged 9 (still running) or 10 (finished)"),
    (lambda s: s["log"].reverse(), "log: row 0 is for generation 2: the rows must be generations 0, 1, 2, ... in order"),
    (lambda s: s.update(finished=""), "finished: the run is not finished, but its log has a row for generation 2, "
                                      "which it has yet to evaluate"),
    (lambda s: s.update(generation=3), "finished: the run is finished (generations) at generation 3, which its log "
                                       "has no row for"),
])
def test_a_generation_counter_out_of_step_with_the_log_is_one_line(small_config: Path, tmp_path: Path, damage,
                                                                  says) -> None:
    folder = tmp_path / "run"
    assert _evolve(str(small_config), "--out", str(folder), "--generations", "2", "--workers", "1", "-q",
                   *QUICK).exit_code == 0
    state = json.loads((folder / "checkpoint.json").read_text())
    assert [row["generation"] for row in state["log"]] == [0, 1, 2] and state["generation"] == 2
    damage(state)
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = _evolve("--resume", str(folder), "-q")
    assert (result.exit_code, result.output) == (1, f"Error: {folder / 'checkpoint.json'}: {says}\n")


def _refused_keeping_the_config(folder: Path, generations: str, line: str) -> None:
    before = (folder / "config.yaml").read_bytes()
    result = _evolve("--resume", str(folder), "--generations", generations, "-q")
    assert (result.exit_code, result.output) == (2, line + "\n")
    assert (folder / "config.yaml").read_bytes() == before


def test_a_missing_seed_from_names_the_key_and_what_to_run_first(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    config = write_config(tmp_path, init__seed_from=["runs/stage1/hall_of_fame.json"])
    monkeypatch.chdir(tmp_path)
    result = _evolve(str(config))
    assert result.exit_code == 1
    assert result.output == (f"Error: {config}: init.seed_from[0]: {tmp_path / 'runs/stage1/hall_of_fame.json'} does not "
                             f"exist: it is written by an earlier run; run that first "
                             f"(dogbot evolve CONFIG --out {tmp_path / 'runs/stage1'})\n")
    assert not (tmp_path / "runs").exists()


def test_an_invalid_seed_from_leaves_no_run_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "bad.json").write_text('{"format": "dogbot-program", "schema_version": 1, "typing": "strict", '
                                       '"program": ["NOPE"]}')
    config = write_config(tmp_path, init__seed_from=["bad.json"])
    monkeypatch.chdir(tmp_path)
    result = _evolve(str(config))
    assert result.exit_code == 1 and result.output.startswith(f"Error: {tmp_path / 'bad.json'}: program")
    assert not (tmp_path / "runs").exists()


def test_a_bad_scheduler_is_one_quick_line_and_leaves_no_run_folder(small_config: Path, tmp_path: Path) -> None:
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "dogbot", "evolve", str(small_config), "--out", str(out),
                           "--scheduler", "nonsense", "-q"], capture_output=True, text=True, timeout=15)
    assert done.returncode == 1
    assert done.stderr == ("Error: nonsense: not a Dask scheduler address (missing port number in address 'nonsense'); "
                           "expected e.g. tcp://10.0.0.5:8786\n")
    assert not out.exists()


def test_a_missing_maze_names_the_config_and_its_maze_key(tmp_path: Path) -> None:
    config = write_config(tmp_path, maze=str(tmp_path / "gone.yaml"))
    result = _evolve(str(config), "--out", str(tmp_path / "run"))
    assert result.output == f"Error: {config}: maze: {tmp_path / 'gone.yaml'}: no such maze file\n"
    assert not (tmp_path / "run").exists()


def test_workers_beyond_the_cores_are_capped_with_a_warning(small_config: Path, tmp_path: Path) -> None:
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), "--workers", "1000", "--generations", "0", "-q")
    assert result.exit_code == 0, result.output
    cores = len(os.sched_getaffinity(0))
    assert result.output.startswith(f"warning: 1000 workers asked for, this machine has {cores} cores; using {cores}\n")


def test_piped_progress_is_a_line_per_generation_with_the_best_so_far(small_config: Path, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "dogbot", "evolve", str(small_config), "--out", str(folder), *QUICK,
                           "--workers", "1"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stdout.splitlines() if line.startswith("gen ")]
    with open(folder / "log.csv", newline="") as handle:
        log = list(csv.DictReader(handle))
    assert [line.split()[1] for line in lines] == [f"{row['generation']}/4" for row in log]
    best_so_far = [max(float(r["best"]) for r in log[: i + 1]) for i in range(len(log))]
    assert [float(line.split()[3]) for line in lines] == [round(b) for b in best_so_far]
    assert f"not solved: generation limit reached (4)" in done.stdout or "solved in generation" in done.stdout


def test_progress_bar_counts_generations_as_the_summary_does() -> None:
    from rich.console import Console

    from dogbot.evolve.checkpoint import RunState
    from dogbot.evolve.run_view import ProgressReporter

    console = Console(force_terminal=True, width=120, record=True)
    state = RunState(generation=7, population=[["FORW"]], rng_state=[])
    state.best = {"evaluation": {"fitness": 1234.0}}
    state.log = [{"elapsed_s": 1.0}, {"elapsed_s": 2.0}]
    row = {"generation": 7, "best": 99.0, "reached_goal": 1, "evaluations": 10, "elapsed_s": 2.0}
    with ProgressReporter(30, 7, console=console) as reporter:
        reporter(state, row)
    shown = console.export_text()
    assert "gen 7/30" in shown and "best 1234" in shown  # generation 7 of 0..30; the run's best, not this row's


def test_resume_validates_generations_and_the_checkpoint_shape(small_config: Path, tmp_path: Path) -> None:
    from dogbot.errors import ConfigError
    from dogbot.evolve.run import prepare

    folder = tmp_path / "run"
    assert _evolve(str(small_config), "--out", str(folder), "--generations", "0", "--workers", "1", "-q").exit_code == 0
    before = (folder / "config.yaml").read_bytes()
    with pytest.raises(ConfigError, match=r"^--generations: generations: must be less than or equal to 100000"):
        prepare(None, resume=folder, generations=10**9)
    assert (folder / "config.yaml").read_bytes() == before  # nothing stored
    (folder / "checkpoint.json").write_text("[]")
    result = _evolve("--resume", str(folder), "-q")
    assert result.output == (f"Error: {folder / 'checkpoint.json'}: expected a JSON object (a dogbot checkpoint), "
                             "got a list of 0\n")


def test_disk_full_while_laying_out_a_run_leaves_no_folder(small_config: Path, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    from dogbot import atomic

    real = atomic.os.replace

    def full_at_the_checkpoint(src, dst):  # type: ignore[no-untyped-def]
        if str(dst).endswith("checkpoint.json"):
            raise OSError(28, "No space left on device")
        real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", full_at_the_checkpoint)
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), "-q")
    assert result.output == f"Error: {tmp_path / 'run' / 'checkpoint.json'}: cannot write: No space left on device\n"
    assert not (tmp_path / "run").exists()


def test_an_existing_run_is_never_cleaned_away(small_config: Path, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    assert _evolve(str(small_config), "--out", str(folder), "--generations", "0", "--workers", "1", "-q").exit_code == 0
    files = sorted(p.name for p in folder.iterdir())
    result = _evolve(str(small_config), "--out", str(folder), "-q")
    assert result.output == f"Error: {folder}: already holds a run; use --resume to continue it\n"
    assert sorted(p.name for p in folder.iterdir()) == files


def test_a_setting_with_an_empty_name_between_dots_is_a_usage_error(small_config: Path, tmp_path: Path) -> None:
    result = _evolve(str(small_config), "--out", str(tmp_path / "run"), "--set", "gp..offspring=3")
    assert result.exit_code == 2
    assert result.output == "Error: --set: 'gp..offspring': an empty name between dots\n"


def test_a_damaged_fitness_name_is_one_line_on_resume(small_config: Path, tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert _evolve(str(small_config), "--out", str(out), "--generations", "0", *QUICK).exit_code == 0
    (out / "fitness.txt").write_bytes(b"\xff\xfe")
    result = _evolve("--resume", str(out), "--generations", "1")
    assert result.exit_code == 1
    assert result.output == f"Error: {out / 'fitness.txt'}: not utf-8 text\n"


def test_a_config_given_as_a_maze_says_so() -> None:
    from dogbot.resources import resolve_config

    config = resolve_config("maze1")
    result = CliRunner().invoke(main, ["maze", "show", str(config)])
    assert result.exit_code == 1
    assert result.output == f"Error: {config}: a config, not a maze file (its maze: names the maze)\n"


def test_a_finished_run_keeps_its_generation_limit(small_config: Path, tmp_path: Path) -> None:
    """The stored limit is the budget the report judges a run by: a resume must not rewrite it."""
    folder = tmp_path / "run"
    state = _finished_run(small_config, folder)
    before = (folder / "config.yaml").read_bytes()
    result = _evolve("--resume", str(folder), "--generations", "0", "-q")  # its own limit: nothing to do
    assert result.exit_code == 0, result.output
    state.update(finished="solved")
    (folder / "checkpoint.json").write_text(json.dumps(state))
    broken = _evolve("--resume", str(folder), "-q")
    assert broken.output == (f"Error: {folder / 'checkpoint.json'}: solved: the run is finished as solved but holds "
                             "no solved entry\n")
    state.update(solved=state["best"])
    (folder / "checkpoint.json").write_text(json.dumps(state))
    config = yaml.safe_load(before)
    config["evolution"]["generations"] = 5
    (folder / "config.yaml").write_text(yaml.safe_dump(config))
    _refused_keeping_the_config(folder, "2", "Error: --generations: this run is finished (solved) with a limit of 5 "
                                             "generations; a limit of 2 would misstate its budget")


@pytest.mark.parametrize("edit, line", [
    (lambda d: d.update(novelty={"threshold": 1.0}), "novelty.points: missing"),
    (lambda d: d.update(novelty={"threshold": -1.0, "points": []}), "novelty.threshold: must be greater than 0"),
    (lambda d: d.update(novelty={"threshold": 1.0, "points": [[1.0]]}),
     "novelty.points[0]: 1 numbers, but this run's behaviours have 2 (x, y per maze)"),
    (lambda d: d["rng_state"][1].__setitem__(-1, 700), "rng_state: not a random.Random state"),
    (lambda d: d["hall_of_fame"][0].pop("key"), "hall_of_fame[0].key: missing"),
    (lambda d: d["best"].update(validation={}), "best.validation.trials: missing"),
    # What best_by: validation ranks on, and the summary prints: a traceback before these were checked.
    (lambda d: d["best"]["validation"].pop("mazes"), "best.validation.mazes: missing"),
    (lambda d: d["hall_of_fame"][0]["validation"]["mazes"][0].pop("rate"), "hall_of_fame[0].validation.mazes[0].rate: missing"),
    (lambda d: d.update(validated=[{"key": d["hall_of_fame"][0]["key"], "generation": 0, "passed": True, "episodes": 3,
                                    "validation": {"x": 1}}]), "validated[0].validation.trials: missing"),
    (lambda d: d["best"]["evaluation"]["trials"][0].update(seed=-1), "best.evaluation.trials[0].seed: must be greater than or equal to 0"),
    (lambda d: d["best"].update(program=["FOO"]), "best.program[0]: unknown token 'FOO'"),
    (lambda d: d["hall_of_fame"][0].update(program=["FOO"]), "hall_of_fame[0].program[0]: unknown token 'FOO'"),
    (lambda d: d["population"].__setitem__(1, ["FOO"]), "population[1][0]: unknown token 'FOO'"),
])
def test_a_damaged_checkpoint_is_one_line_naming_the_file_and_key_before_anything_runs(
        small_config: Path, tmp_path: Path, edit, line: str) -> None:
    folder = tmp_path / "run"
    state = _finished_run(small_config, folder)
    state.update(finished="", generation=1)  # stopped, to be resumed
    edit(state)
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = _evolve("--resume", str(folder), "--workers", "1", "-q")
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {folder / 'checkpoint.json'}: {line}"), result.output
    assert len(result.output.splitlines()) == 1


def test_a_record_whose_validation_is_null_is_validated_again_on_resume(small_config: Path, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    state = _finished_run(small_config, folder)
    block = state["hall_of_fame"][0]["validation"]
    state["hall_of_fame"][0]["validation"] = None
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = _evolve("--resume", str(folder), "--workers", "1", "-q")
    assert result.exit_code == 0, result.output
    assert json.loads((folder / "checkpoint.json").read_text())["hall_of_fame"][0]["validation"] == block


def test_a_run_that_did_not_stop_on_a_solution_is_not_called_solved(small_config: Path, tmp_path: Path) -> None:
    # The report and the sweep count a run solved only when it stopped on a candidate that
    # passed validation; the closing line must not say "solved" for one that did not.
    from dogbot.evolve.checkpoint import RunState
    from dogbot.evolve.run_view import summary

    state = RunState(**{k: v for k, v in _finished_run(small_config, tmp_path / "run").items() if k not in ("checkpoint_version", "simulator_model")})
    assert state.finished == "generations" and state.best is not None
    state.best["validation"]["passed"] = True
    first = summary(state, str(tmp_path / "run")).splitlines()[0]
    assert first == "not stopped on a solution: generation limit reached (0), but the best program passes validation"


def test_the_summary_says_when_the_best_is_a_finalist(small_config: Path, tmp_path: Path) -> None:
    # A finalist is in no other file of the run folder: the closing lines are where it shows.
    from dogbot.evolve.checkpoint import RunState
    from dogbot.evolve.run_view import summary

    state = RunState(**{k: v for k, v in _finished_run(small_config, tmp_path / "run").items() if k not in ("checkpoint_version", "simulator_model")})
    assert "finalist" not in summary(state, "run")
    state.finalists = [{**state.best, "program": ["FORW"]}]
    assert "finalist" not in summary(state, "run")  # another program
    state.finalists.append(dict(state.best))
    second = summary(state, "run").splitlines()[1]
    assert second.startswith(f"best fitness {state.best['evaluation']['fitness']:.1f} (generation "
                             f"{state.best['generation']}, {state.best['size']} nodes, a finalist: turned away by "
                             "the stopping rule, chosen on its validation); ")


@pytest.mark.parametrize("stored, made", [(3, "simulator model 3"), (None, "an unrecorded simulator model")])
def test_a_run_the_simulator_changed_under_is_refused_on_resume(small_config: Path, tmp_path: Path, stored, made) -> None:
    # Resumed under other physics its remaining generations would walk other trajectories than
    # its first: the run would equal no uninterrupted one.
    from dogbot.sim.simulator import MODEL_VERSION

    folder = tmp_path / "run"
    state = _finished_run(small_config, folder)
    assert state["simulator_model"] == MODEL_VERSION == 4
    if stored is None:
        del state["simulator_model"]  # a checkpoint from before the field
    else:
        state["simulator_model"] = stored
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = _evolve("--resume", str(folder), "--generations", "1", "-q")
    assert (result.exit_code, result.output) == (1, (
        f"Error: {folder / 'checkpoint.json'}: simulator_model: made with {made}, this is model 4: resumed, its "
        "generations would walk other trajectories; resume it with the dogbot that made it\n"))
    # Reporting it only reads its figures: any model's run is reported, and the report says which model.
    report = tmp_path / "report.md"
    reported = CliRunner().invoke(main, ["report", str(folder), "--out", str(report)])
    assert reported.exit_code == 0, reported.output
    assert "unreadable" not in report.read_text()
    assert re.search(r"^\| \S+ \| 1 \| ", report.read_text(), re.M)  # one run counted
    assert f"Made with {made}; today's is model 4." in report.read_text()
    # Beside a run of today's model, the group says that it mixes two physics.
    today = tmp_path / "today"  # another seed: the same seed twice is one run to the report
    assert _evolve(str(small_config), "--out", str(today), "--generations", "0", "--workers", "1", "-q", "--seed", "5",
                   *QUICK).exit_code == 0
    assert CliRunner().invoke(main, ["report", str(folder), str(today), "--out", str(report)]).exit_code == 0
    assert "**Runs of several simulator models, in one group**" in report.read_text()
    assert "Made with" not in report.read_text()
