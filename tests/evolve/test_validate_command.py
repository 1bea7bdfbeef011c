"""``dogbot validate`` on a real best.json: the numbers, workers, --set, --maze, the fan, old records."""

import json
import re

import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.evolve.validate_command import validate_command

from ..support.runs import run
from .conftest import REPO


@pytest.fixture(scope="module")
def best_file(tmp_path_factory):
    from .conftest import write_config

    directory = tmp_path_factory.mktemp("validate")
    run(write_config(directory), directory / "run")
    return directory / "run" / "best.json"


def validate(*args):
    result = CliRunner().invoke(main, ["validate", *map(str, args)])
    return result.exit_code, result.output


def test_validate_reproduces_the_records_block(best_file):
    code, output = validate(best_file)
    assert code == 0, output
    block = json.loads(best_file.read_text())["validation"]
    assert f"maze1: {block['successes']}/{block['trials']} reach the goal" in output
    assert ("passes" if block["passed"] else "fails") + " validation" in output
    assert f"reproduces the record's validation ({block['successes']}/{block['trials']})" in output


def test_validate_prints_the_same_numbers_for_one_and_two_workers(best_file):
    one = validate(best_file, "--trials", "6", "--workers", "1")
    two = validate(best_file, "--trials", "6", "--workers", "2")
    assert one == two and one[0] == 0


def test_several_mazes_get_a_row_each_and_a_total(best_file):
    code, output = validate(best_file, "--trials", "4", "--maze", REPO / "mazes" / "maze1.yaml",
                            "--maze", REPO / "mazes" / "maze2.yaml")
    assert code == 0, output
    lines = output.splitlines()
    assert [line.split(":")[0] for line in lines[1:4]] == ["maze1", "maze2", "all mazes"]
    assert "/8 reach the goal" in lines[3] and "on every maze" in lines[4]


def test_a_shipped_mazes_name_and_a_run_folder_are_taken(best_file):
    code, output = validate(best_file.parent, "--trials", "2", "--maze", "maze2")
    assert code == 0, output
    lines = output.splitlines()
    assert lines[0] == f"validating {best_file}: 2 fresh episodes per maze"
    assert re.match(r"maze2: [012]/2 reach the goal", lines[1]) and len(lines) == 3  # one maze, then the verdict


def test_an_unwritable_fan_is_refused_before_any_episode(best_file, tmp_path, monkeypatch):
    from dogbot.evolve import validate_command as module

    monkeypatch.setattr(module, "validate", lambda *a, **k: pytest.fail("episodes ran before the output was checked"))
    code, output = validate(best_file, "--out", tmp_path / "fan.gif")
    assert code == 1
    assert output == f"Error: {tmp_path / 'fan.gif'}: cannot write a .gif picture; use one of .png, .svg, .pdf, .jpg, .jpeg\n"


def test_the_fan_help_names_every_format():
    result = CliRunner().invoke(main, ["validate", "--help"])
    assert ".png, .svg, .pdf or .jpg" in " ".join(result.output.split())


def test_a_changed_gait_changes_the_episodes(best_file, tmp_path):
    record = json.loads(best_file.read_text())
    record.update(program=["FORW"], text="FORW")  # a program that uses the changed motion
    forward = best_file.parent / "forward.json"
    forward.write_text(json.dumps(record))
    lines = []
    plain = validate_command(str(forward), trials=4, out=str(tmp_path / "a.png"), echo=lines.append)
    changed = validate_command(str(forward), trials=4, settings=["robot.gait.FORW.turn=0.3"],
                               out=str(tmp_path / "b.png"), echo=lines.append)
    assert any("with robot.gait.FORW.turn=0.3" in line for line in lines)
    assert [e.seed for e in plain.episodes] == [e.seed for e in changed.episodes]
    assert [e.path for e in plain.episodes] != [e.path for e in changed.episodes]


def test_a_bad_setting_is_one_line(best_file):
    code, output = validate(best_file, "--set", "robot.gait.FORW.turnn=1")
    assert code == 1 and output.count("\n") == 1
    assert output.startswith("Error: --set: robot.gait.FORW.turnn:")


def test_the_fan_is_drawn(best_file, tmp_path):
    code, output = validate(best_file, "--trials", "5", "--out", tmp_path / "fan.png")
    assert code == 0, output
    assert (tmp_path / "fan.png").read_bytes().startswith(b"\x89PNG")
    assert f"wrote {tmp_path / 'fan.png'}" in output


def test_an_old_record_is_validated_with_a_note(best_file, tmp_path):
    record = json.loads(best_file.read_text())
    record["schema_version"] = 1
    del record["validation"]
    old = best_file.parent / "old.json"
    old.write_text(json.dumps(record))
    code, output = validate(old, "--trials", "3")
    assert code == 0, output
    assert output.splitlines()[0].startswith(f"note: {old}: schema version 1")


def test_the_fan_names_the_settings_it_was_drawn_under(best_file, tmp_path, monkeypatch):
    from dogbot.viz import fan

    drawn, real = [], fan.fan_figure

    def keep(*args, **kwargs):  # the real figure, kept to read its title
        drawn.append(real(*args, **kwargs))
        return drawn[-1]

    monkeypatch.setattr(fan, "fan_figure", keep)
    settings = ["robot.gait.FORW.turn=-0.16", "robot.randomize=null"]
    code, output = validate(best_file, "--trials", "3", "--out", tmp_path / "fan.png",
                            *[arg for s in settings for arg in ("--set", s)])
    assert code == 0, output
    (figure,) = drawn
    (title,) = [ax.get_title() for ax in figure.axes]
    first, under = title.splitlines()
    assert "/3 reach the goal" in first and under == "with robot.gait.FORW.turn=-0.16, robot.randomize=null"
    code, output = validate(best_file, "--trials", "3", "--out", tmp_path / "plain.png")
    assert code == 0, output
    assert "\n" not in drawn[1].axes[0].get_title()  # the program's own config: nothing to add
WALL_FOLLOWER_TEXT = "IF_NOT SR IF_NOT TS4 FORW RIGHT LEFT"  # dogbot.evolve.reference.WALL_FOLLOWER


def test_a_hand_written_program_is_validated_under_a_shipped_config(best_file):
    from dogbot.config import load_config
    from dogbot.evolve.reference import WALL_FOLLOWER, program_key
    from dogbot.evolve.validation import validate as run_validation
    from dogbot.experiment import Experiment

    code, output = validate("--program", WALL_FOLLOWER_TEXT, "--config", "maze1", "--trials", "6")
    assert code == 0, output
    experiment = Experiment.from_config(load_config(REPO / "configs" / "maze1.yaml"))
    expected = run_validation([experiment], program_key(WALL_FOLLOWER), 6)
    counts = expected.mazes[0]
    assert f"maze1: {counts.successes}/6 reach the goal" in output
    assert output.startswith(f"validating {WALL_FOLLOWER_TEXT} (with maze1): 6 fresh episodes")
    # Pasted from a best.json's token list, the same program.
    pasted = validate("--program", '["IF_NOT", "SR", "IF_NOT", "TS4", "FORW", "RIGHT", "LEFT"]',
                      "--config", "maze1", "--trials", "6")
    assert pasted == (code, output)


@pytest.mark.parametrize("program, message", [
    ("IF_OR SR TS1 LEFTT FORW", "token[3]: unknown token 'LEFTT'; expected one of IF_NOT"),
    ("IF_OR SR TS1 LEFT", "token[0]: truncated program: IF_OR needs 4 arguments, got 3"),
    ("IF_NOT FORW SL LEFT", "token[1]: FORW is an action where IF_NOT at token[0] needs a condition"),
])
def test_a_bad_hand_written_program_is_one_line(program, message):
    code, output = validate("--program", program, "--config", "maze1")
    assert code == 1 and output.count("\n") == 1, output
    assert output.startswith("Error: --program: ") and message in output, output


@pytest.mark.parametrize("args", [[], ["BEST", "--program", "FORW", "--config", "maze1"], ["--program", "FORW"],
                                  ["BEST", "--config", "maze1"]])
def test_program_and_config_go_together_instead_of_a_file(args):
    code, output = validate(*args)
    assert code == 2 and "Traceback" not in output, output
