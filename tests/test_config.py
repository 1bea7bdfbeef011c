"""Experiment-config validation: one line naming the file and the key path."""

import pytest
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import load_config
from dogbot.errors import ConfigError
from tests.evolve.conftest import REPO


def write(tmp_path, text):
    path = tmp_path / "exp.yaml"
    path.write_text(f"maze: {REPO / 'mazes' / 'maze1.yaml'}\n" + text)
    return path


@pytest.mark.parametrize(
    "text, key, message",
    [
        ("colour: red\n", "colour", "unknown key"),
        ("gp: {populaton: 5}\n", "gp.populaton", "unknown key; did you mean population?"),
        # The misspelt key, not the required one it leaves out: "step: missing" would mislead.
        ("robot: {gait: {FORW: {stpe: 11, turn: 0}}}\n", "robot.gait.FORW.stpe", "unknown key; did you mean step?"),
        ("gp: {population: 0}\n", "gp.population", "must be greater than or equal to 1, got an integer (0)"),
        ("gp: {probabilities: {crossover: 0.7}}\n", "gp.probabilities", "must sum to 1, got 1.1"),
        ("robot: {gait: {FORW: {step: fast, turn: 0}}}\n", "robot.gait.FORW.step", "expected a number, got a string ('fast')"),
        ("gp: {typing: sloppy}\n", "gp.typing", "must be 'strict' or 'loose', got a string ('sloppy')"),
        ("episode: {max_steps: 1.5}\n", "episode.max_steps", "expected an integer"),
        ("gp: {init_depth: [2, 4, 6]}\n", "gp.init_depth", "List should have at most 2 items"),
    ],
)
def test_config_errors_name_the_key(tmp_path, text, key, message):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as caught:
        load_config(path)
    assert caught.value.key == key
    assert message in caught.value.message
    assert str(caught.value).startswith(f"{path}: {key}: ")


def test_defaults_are_the_papers(tmp_path):
    config = load_config(write(tmp_path, ""))
    assert (config.gp.population, config.gp.parents, config.gp.offspring, config.gp.elite) == (100, 100, 500, 10)
    p = config.gp.probabilities
    assert (p.reproduction, p.crossover, p.mutation, p.permutation) == (0.1, 0.6, 0.2, 0.1)
    assert (config.episode.max_steps, config.episode.dead_repeats) == (100, 50)
    # The gait is the twin's, trimmed to the paper's one measurement of FORW's drift (-0.12306 rad a cycle).
    assert config.robot.gait.FORW.turn == pytest.approx(-0.12306, abs=0.0005)
    assert config.gp.init_depth == [2, 4] and config.gp.max_depth == 8


def test_a_section_given_in_part_keeps_the_other_defaults(tmp_path):
    config = load_config(write(tmp_path, "robot: {gait: {FORW: {turn: -0.16}}}\n"))
    forw, default = config.robot.gait.FORW, load_config(write(tmp_path, "")).robot.gait.FORW
    assert forw.turn == -0.16
    assert (forw.step, forw.step_sd, forw.turn_sd) == (default.step, default.step_sd, default.turn_sd) == (9.96, 0.78, 0.0668)
    assert config.robot.gait.BACK == load_config(write(tmp_path, "")).robot.gait.BACK


@pytest.mark.parametrize(
    "text, message",
    [
        # FORW's 9.96 cm, 6 sd of noise and the drift's arc at the feeler tips make 28.5 cm, so FORW needs 3 substeps.
        ("robot: {substeps: 1}\n", "gait.FORW: a cycle can move the robot up to 28.5 cm, 28.5 cm a substep "
         "(substeps: 1); above 10 cm a substep the contact solver lets the robot through walls: "
         "raise substeps to 3 or shorten the gait"),
        # The per-episode envelope counts: FORW's mean step may be 1.9 x 40 cm.
        ("robot: {substeps: 9, randomize: {step: 0.9}, gait: {FORW: {step: 40.0}}}\n", "raise substeps to 10"),
        ("robot: {gait: {LEFT: {turn_sd: 5.0}}}\n", "gait.LEFT: a cycle can move the robot up to 818 cm"),
        ("robot: {gait: {BACK: {step: -1.0e+200}}}\n", "walls: shorten the gait"),
    ],
)
def test_a_gait_too_fast_for_the_contact_solver_is_refused(tmp_path, text, message):
    with pytest.raises(ConfigError) as caught:
        load_config(write(tmp_path, text))
    assert caught.value.key == "robot"
    assert message in caught.value.message


def test_a_gait_value_must_be_finite(tmp_path):
    with pytest.raises(ConfigError) as caught:
        load_config(write(tmp_path, "robot: {gait: {FORW: {turn: .nan}}}\n"))
    assert (caught.value.key, caught.value.message) == ("robot.gait.FORW.turn", "must be a finite number, got a number (nan)")


def test_the_shipped_gait_needs_four_substeps(tmp_path):
    """LEFT's 0.59 rad turn and its spread swing the feelers' tips up to 36.3 cm a cycle;
    the default of 8 substeps keeps a margin."""
    assert load_config(write(tmp_path, "robot: {substeps: 4}\n")).robot.substeps == 4
    with pytest.raises(ConfigError) as caught:
        load_config(write(tmp_path, "robot: {substeps: 3}\n"))
    assert "gait.LEFT: a cycle can move the robot up to 36.3 cm" in caught.value.message


def test_cli_bad_config_is_one_line_exit_1(tmp_path):
    path = write(tmp_path, "gp: {offspring: -3}\n")
    result = CliRunner().invoke(main, ["evolve", str(path), "--out", str(tmp_path / "run")])
    assert result.exit_code == 1
    assert result.output == f"Error: {path}: gp.offspring: must be greater than or equal to 1, got an integer (-3)\n"


def test_cli_missing_config_file(tmp_path):
    result = CliRunner().invoke(main, ["evolve", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {tmp_path / 'nope.yaml'}: ")


def test_cli_usage_errors_exit_2(tmp_path):
    result = CliRunner().invoke(main, ["evolve"])
    assert result.exit_code == 2
    result = CliRunner().invoke(main, ["evolve", "x.yaml", "--workers", "0"])
    assert result.exit_code == 2


def test_version_and_help_alias():
    from dogbot import __version__

    result = CliRunner().invoke(main, ["--version"])
    assert result.exit_code == 0 and __version__ in result.output
    short, long = CliRunner().invoke(main, ["-h"]), CliRunner().invoke(main, ["--help"])
    assert short.exit_code == 0 and short.output == long.output and "evolve" in short.output
