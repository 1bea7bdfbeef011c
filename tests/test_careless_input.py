"""What a careless user types, across commands: one line naming the file (or option) and the
key, the exit code pinned, never a traceback and never a silent change of meaning."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from dogbot.cli import main

REPO = Path(__file__).resolve().parents[1]
MAZE1 = REPO / "mazes" / "maze1.yaml"
QUICK = ["--workers", "1", "--generations", "0", "--set", "gp.population=8", "--set", "gp.parents=6",
         "--set", "gp.offspring=8", "--set", "gp.elite=2", "--set", "evolution.validation.trials=5"]


def invoke(*args: str):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(main, [str(a) for a in args])


def one_line(result, code: int, line: str) -> None:  # type: ignore[no-untyped-def]
    assert (result.exit_code, result.output) == (code, line + "\n"), result.output


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run") / "r"
    assert invoke("evolve", "maze1", "--out", out, "-q", *QUICK).exit_code == 0
    return out


@pytest.mark.parametrize("setting, line", [
    ("robot.gait.FORW.step=.nan", "Error: --set: robot.gait.FORW.step: must be a finite number, got a number (nan)"),
    ("robot.gait.FORW.step_sd=.inf", "Error: --set: robot.gait.FORW.step_sd: must be a finite number, got a number (inf)"),
    ("episode.steps_per_metre=.inf", "Error: --set: episode.steps_per_metre: must be a finite number, got a number (inf)"),
])
def test_not_a_number_or_infinity_is_refused_before_anything_runs(tmp_path: Path, setting: str, line: str) -> None:
    one_line(invoke("evolve", "maze1", "--out", tmp_path / "r", "--set", setting, *QUICK), 1, line)
    assert not (tmp_path / "r").exists()
    config = tmp_path / "inf.yaml"
    config.write_text(f"maze: {MAZE1}\nfitness: {{goal: .inf}}\n")
    one_line(invoke("evolve", config, "--out", tmp_path / "r", *QUICK), 1,
             f"Error: {config}: fitness.goal: must be a finite number, got a number (inf)")


def test_set_into_a_section_that_is_not_a_mapping_is_refused_not_replaced(tmp_path: Path) -> None:
    config = tmp_path / "list.yaml"
    config.write_text(f"maze: {MAZE1}\ngp: [1, 2]\n")
    one_line(invoke("evolve", config, "--out", tmp_path / "r", "--set", "gp.population=8"), 1,
             "Error: --set: gp.population: cannot be set: gp is a list of 2, not a mapping")
    one_line(invoke("evolve", "maze1", "--out", tmp_path / "r", "--set", "maze.cols=3"), 1,
             "Error: --set: maze.cols: cannot be set: maze is a string ('../mazes/maze1.yaml'), not a mapping")


def test_twin_commands_take_a_shipped_config_by_name_and_bad_values_exit_1() -> None:
    from dogbot.errors import ConfigError
    from dogbot.twinlab.settings import twin_settings

    settings, seed, name = twin_settings("maze1", [])
    assert name == "maze1.yaml" and seed == 1
    with pytest.raises(ConfigError) as caught:
        twin_settings(None, ["twin.friction=.nan"])
    assert str(caught.value).startswith("--set: twin.friction: must be a finite number")


@pytest.mark.parametrize("args, option", [
    (["validate", "maze1-wall-follower", "--trials", "99999999"], "--trials"),
    (["validate", "maze1-wall-follower", "--workers", "99999"], "--workers"),
    (["replay", "maze1-wall-follower", "--steps", "999999999"], "--steps"),
    (["baseline", "random", "maze1", "--episodes", "9999999999"], "--episodes"),
])
def test_sizes_on_the_command_line_are_bounded(args: list[str], option: str) -> None:
    result = invoke(*args)
    assert result.exit_code == 2 and f"Invalid value for '{option}'" in result.output and "is not in the range" in result.output


def test_a_damaged_program_file_is_one_line(run_folder: Path, tmp_path: Path) -> None:
    record = json.loads((run_folder / "best.json").read_text())
    bad = tmp_path / "best.json"
    bad.write_text(json.dumps({**record, "validation": "x"}))
    one_line(invoke("validate", bad, "--trials", "1"), 1, f"Error: {bad}: validation: expected a mapping, got a string ('x')")
    fame = json.loads((run_folder / "hall_of_fame.json").read_text())
    fame["entries"][0] = "x"
    (tmp_path / "hall.json").write_text(json.dumps(fame))
    one_line(invoke("replay", tmp_path / "hall.json"), 1,
             f"Error: {tmp_path / 'hall.json'}: entries[0]: expected a program record (a mapping), got a string ('x')")


def test_mazes_are_bounded_in_size(tmp_path: Path) -> None:
    data = yaml.safe_load(MAZE1.read_text())
    data["goal"]["radius"] = 1e300
    (tmp_path / "goal.yaml").write_text(yaml.safe_dump(data))
    one_line(invoke("maze", "show", tmp_path / "goal.yaml", "-o", tmp_path / "x.png"), 1,
             f"Error: {tmp_path / 'goal.yaml'}: goal.radius: must be less than or equal to 2000, got a number (1e+300)")
    rows = ["#" * 40] + ["#S" + "." * 36 + "G#"] + ["#" * 40]
    (tmp_path / "grid.yaml").write_text(yaml.safe_dump({"name": "big", "grid": {"cell": 500, "rows": "\n".join(rows)}}))
    one_line(invoke("maze", "show", tmp_path / "grid.yaml", "-o", tmp_path / "x.png"), 1,
             f"Error: {tmp_path / 'grid.yaml'}: grid.rows: 40 columns of 500 cm make a side of 20000 cm; at most 2000")
    assert not (tmp_path / "x.png").exists()


def test_a_run_folder_without_its_checkpoint_is_not_started_over(run_folder: Path, tmp_path: Path) -> None:
    import shutil

    folder = tmp_path / "r"
    shutil.copytree(run_folder, folder)
    (folder / "checkpoint.json").unlink()
    best = (folder / "best.json").read_bytes()
    one_line(invoke("evolve", "--resume", folder, "-q"), 1,
             f"Error: {folder}: holds best.json, hall_of_fame.json, log.csv but no checkpoint.json, so it cannot be "
             "resumed; restore the checkpoint, or start the run in another folder")
    assert (folder / "best.json").read_bytes() == best


@pytest.mark.parametrize("edit, line", [
    (lambda d: d.update(learner={"rng": "x"}), "learner.rng: expected a mapping, got a string ('x')"),
    (lambda d: d["learner"]["rng"].update(bit_generator="MT19937"), "learner.rng.bit_generator: "),
    (lambda d: d["learner"].update(q=[[0.0] * 4] * 3), "learner.q: "),
    (lambda d: d["best"].pop("evaluation"), "best.evaluation: missing"),
    (lambda d: d["best"].update(program=["EVIL"]), "best.program[0]: unknown token 'EVIL'"),
    (lambda d: d.update(finished="solved"), "finished: 'solved' with solved null"),
    (lambda d: d.update(round=d["round"] + 1), "round: 2 with 1 log rows (one per round run)"),
])
def test_a_damaged_baseline_checkpoint_is_one_line_on_resume(tmp_path: Path, edit, line: str) -> None:
    pytest.importorskip("gymnasium", reason="the gym extra is not installed (pip install 'dogbot[gym]')")
    folder = tmp_path / "q"
    # seed 4: a run that ends by its budget (seed 3's solves maze 1 with the shipped gait)
    made = invoke("baseline", "qlearning", "maze1", "--episodes", "30", "--seed", "4", "--out", folder, "-q",
                  "--set", "evolution.validation.trials=5")
    assert made.exit_code == 0, made.output
    state = json.loads((folder / "checkpoint.json").read_text())
    state.update(finished="", budget=60)
    edit(state)
    (folder / "checkpoint.json").write_text(json.dumps(state))
    result = invoke("baseline", "qlearning", "--resume", folder, "-q")
    assert result.exit_code == 1 and len(result.output.splitlines()) == 1, result.output
    assert result.output.startswith(f"Error: {folder / 'checkpoint.json'}: {line}"), result.output


def test_a_maze_given_as_a_config_a_float_count_and_non_utf8_yaml_say_what_they_are(tmp_path: Path) -> None:
    one_line(invoke("evolve", MAZE1, "--out", tmp_path / "r"), 1,
             f"Error: {MAZE1}: a maze, not a config: a config names it under maze: (or give a shipped config such as maze1)")
    config = tmp_path / "float.yaml"
    config.write_text(f"maze: {MAZE1}\ngp: {{population: 10.0}}\n")
    one_line(invoke("evolve", config, "--out", tmp_path / "r"), 1,
             f"Error: {config}: gp.population: expected an integer, got a number (10.0)")
    (tmp_path / "utf16.yaml").write_bytes(b"\xff\xfe" + "maze: x\n".encode("utf-16-le"))
    one_line(invoke("evolve", tmp_path / "utf16.yaml", "--out", tmp_path / "r"), 1,
             f"Error: {tmp_path / 'utf16.yaml'}: not utf-8 text")
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("setting, key", [
    ('"zz"', "maze_sha256"),
    ('["zz"]', "maze_sha256[0]"),
])
def test_a_bad_maze_hash_names_the_key_the_user_wrote_and_what_a_hash_is(tmp_path: Path, setting: str, key: str) -> None:
    # The key path carries no union member (``maze_sha256.constrained-str``), and a list's bad item is
    # reported, not "expected a string"; the message says what a hash looks like, not the pattern.
    config = tmp_path / "hash.yaml"
    config.write_text(f"maze: [{MAZE1}]\nmaze_sha256: {setting}\n")
    one_line(invoke("evolve", config, "--out", tmp_path / "r", *QUICK), 1,
             f"Error: {config}: {key}: expected a SHA-256 digest (64 lowercase hex digits), got a string ('zz')")


def test_a_maze_set_on_the_command_line_is_a_path_from_the_working_directory(tmp_path: Path, monkeypatch) -> None:
    # A shipped config lives inside the package: its own maze paths are relative to it, but a path the
    # user types is relative to where they typed it, and a missing one blames --set, not the config.
    (tmp_path / "mine.yaml").write_bytes((REPO / "mazes" / "maze2.yaml").read_bytes())
    monkeypatch.chdir(tmp_path)
    from dogbot.config import parse_settings
    # Absolute as soon as it is read: a sweep stores it, and its Dask workers read it elsewhere.
    assert parse_settings(["maze=mine.yaml"]) == {"maze": str(tmp_path / "mine.yaml")}
    assert invoke("evolve", "maze1", "--set", "maze=mine.yaml", "--out", "r", "-q", *QUICK).exit_code == 0
    stored = yaml.safe_load((tmp_path / "r" / "config.yaml").read_text())
    assert stored["maze_sha256"] == json.loads((tmp_path / "r" / "best.json").read_text())["config"]["maze_sha256"]
    from dogbot.maze.loader import load_maze
    assert stored["maze_sha256"] == load_maze(tmp_path / "mine.yaml").sha256
    # A shipped maze by name, as a config is given.
    assert invoke("evolve", "maze1", "--set", "maze=[mine.yaml, maze2-uturn]", "--out", "r2", "-q", *QUICK).exit_code == 0
    stored = yaml.safe_load((tmp_path / "r2" / "config.yaml").read_text())
    assert stored["maze_sha256"][1] == load_maze(REPO / "mazes" / "maze2-uturn.yaml").sha256
    result = invoke("evolve", "maze1", "--set", "maze=[mine.yaml, gone.yaml]", "--out", "r3", *QUICK)
    assert (result.exit_code, result.output.partition(" (shipped:")[0]) == (
        1, "Error: --set: maze[1]: gone.yaml: no such maze file, and no shipped maze of that name")
    one_line(invoke("evolve", "maze1", "--set", f"maze={tmp_path / 'gone.yaml'}", "--out", "r3", *QUICK), 1,
             f"Error: --set: maze: {tmp_path / 'gone.yaml'}: no such maze file")
    assert not (tmp_path / "r3").exists()


def test_an_elite_larger_than_a_generation_or_a_dead_cache_setting_is_refused_before_a_run(tmp_path: Path) -> None:
    # Accepted before, then a traceback after generation 0 (breeding draws the elite from those kept);
    # cache: false did nothing. A baseline shares the schema but not the breeding, so only evolve refuses.
    one_line(invoke("evolve", "maze1", "--out", tmp_path / "r", "--set", "gp.population=8"), 1,
             "Error: --set: gp.elite: 10 exceeds gp.population (8): the elite is drawn from those kept")
    config = tmp_path / "small.yaml"
    config.write_text(f"maze: {MAZE1}\ngp: {{offspring: 5}}\nevaluation: {{cache: false}}\n")
    one_line(invoke("evolve", config, "--out", tmp_path / "r"), 1,
             f"Error: {config}: gp.elite: 10 exceeds gp.offspring (5): the elite is drawn from those kept")
    config.write_text(f"maze: {MAZE1}\nevaluation: {{cache: false}}\n")
    result = invoke("evolve", config, "--out", tmp_path / "r")
    assert result.exit_code == 1 and result.output.startswith(f"Error: {config}: evaluation.cache: false is not offered")
    assert not (tmp_path / "r").exists()
    pytest.importorskip("gymnasium", reason="the gym extra is not installed (pip install 'dogbot[gym]')")
    tables = invoke("baseline", "random", "maze1", "--episodes", "21", "--out", tmp_path / "b", "-q",
                    "--set", "gp.population=7", "--set", "evolution.validation.trials=5")
    assert tables.exit_code == 0, tables.output  # rounds of 7 random tables: no elite involved


def test_files_too_deep_or_with_too_long_numbers_or_list_keys_are_one_line(tmp_path: Path) -> None:
    deep_json, deep_yaml = tmp_path / "deep.json", tmp_path / "deep.yaml"
    deep_json.write_text("[" * 1000 + "]" * 1000)
    deep_yaml.write_text("x: " + "[" * 1000 + "]" * 1000 + "\n")
    long_seed, list_key = tmp_path / "long.yaml", tmp_path / "key.yaml"
    long_seed.write_text("seed: " + "9" * 5000 + "\n")
    list_key.write_text("? [a]\n: 2\n")
    one_line(invoke("replay", deep_json), 1, f"Error: {deep_json}: not a dogbot file: nested too deeply")
    one_line(invoke("maze", "show", deep_yaml), 1, f"Error: {deep_yaml}: not a dogbot file: nested too deeply")
    one_line(invoke("evolve", long_seed), 1, f"Error: {long_seed}: not a dogbot file: Exceeds the limit (4300 digits) "
             "for integer string conversion: value has 5000 digits")
    one_line(invoke("maze", "show", list_key), 1, f"Error: {list_key}: YAML syntax error at line 1, column 3: a list as a key")
    one_line(invoke("evolve", REPO / "configs" / "maze1.yaml", "--set", "seed=" + "9" * 5000), 2,
             "Error: --set: seed: Exceeds the limit (4300 digits) for integer string conversion: value has 5000 digits")


def test_set_maze_on_a_run_config_with_a_maze_hash_runs_in_the_new_maze(run_folder: Path, tmp_path: Path) -> None:
    # The stored hash belongs to the run's own maze: it must not call maze 2 "changed".
    result = invoke("evolve", run_folder / "config.yaml", "--set", "maze=maze2", "--out", tmp_path / "m2", *QUICK)
    assert result.exit_code == 0, result.output
    copied = tmp_path / "m2" / yaml.safe_load((tmp_path / "m2" / "config.yaml").read_text())["maze"]
    assert copied.read_bytes() == (REPO / "mazes" / "maze2.yaml").read_bytes()


def test_blame_falls_on_what_the_user_gave(tmp_path: Path) -> None:
    # The config's missing maze is the config's; a family too small is the family file's;
    # a step limit past the brain's counter is --steps', not the program file's.
    (tmp_path / "sub").mkdir()
    config = tmp_path / "sub" / "c3.yaml"
    config.write_text("maze: nonexist.yaml\n")
    one_line(invoke("validate", "--program", "FORW", "--config", config), 1,
             f"Error: {config}: maze: {tmp_path / 'sub' / 'nonexist.yaml'}: no such maze file")
    family = tmp_path / "fam.yaml"
    family.write_text("maze: {train: [0, 10], test: [11, 20]}\n")
    result = invoke("validate", "maze1-wall-follower", "--family", family)
    assert result.exit_code == 1 and result.output.startswith(f"Error: {family}: maze.test: the family gives only ")
    one_line(invoke("replay", "maze1-wall-follower", "--port", "brain-sim", "--steps", "70000"), 2,
             "Error: --steps: 70000: the brain counts up to 65535")


def test_what_a_user_gives_instead_of_a_missing_maze_is_taken(tmp_path: Path) -> None:
    # --family and --set maze both replace the config's maze: its missing file is no error then.
    (tmp_path / "sub").mkdir()
    config = tmp_path / "sub" / "c3.yaml"
    config.write_text("maze: nonexist.yaml\n")
    by_family = invoke("validate", "--program", "FORW", "--config", config, "--family", "generalist",
                       "--mazes", "1", "--trials", "2")
    assert by_family.exit_code == 0 and "fails validation" in by_family.output, by_family.output
    by_set = invoke("validate", "--program", "FORW", "--config", config, "--set", "maze=maze2", "--trials", "2")
    assert by_set.exit_code == 0 and "maze2: 0/2 reach the goal" in by_set.output, by_set.output


def test_a_record_family_too_small_names_the_key_inside_the_record(run_folder: Path, tmp_path: Path) -> None:
    record = json.loads((run_folder / "best.json").read_text())
    record["config"]["maze"] = {"train": [0, 10], "test": [11, 20], "drawn": [0]}
    record["config"]["maze_sha256"] = None
    damaged = tmp_path / "best.json"
    damaged.write_text(json.dumps(record))
    result = invoke("validate", damaged, "--mazes", "20", "--trials", "1")
    assert result.exit_code == 1 and result.output.startswith(f"Error: {damaged}: config.maze.test: "), result.output
