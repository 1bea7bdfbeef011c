"""evolution.validation.body: a run can validate its candidates on the MuJoCo twin, so that it is
solved only when the physical model walks its winner, and dogbot validate reproduces that verdict."""

from __future__ import annotations

from pathlib import Path

import yaml
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.config import load_config
from dogbot.evolve.family import validation_experiments
from dogbot.experiment import Experiment
from dogbot.vocabulary import SIM, TWIN

REPO = Path(__file__).resolve().parents[2]


def config_file(tmp_path: Path, body: str) -> Path:
    path = tmp_path / f"{body}.yaml"
    path.write_text(yaml.safe_dump({"maze": str(REPO / "mazes" / "maze2.yaml"), "evolution": {"validation": {"body": body}}}))
    return path


def test_a_run_validates_on_the_body_its_config_names(tmp_path: Path) -> None:
    for body in (SIM, TWIN):
        experiment = Experiment.from_config(load_config(config_file(tmp_path, body)))
        assert experiment.body_kind == SIM  # evolution itself runs in the simulator
        assert [x.body_kind for x in validation_experiments(experiment)] == [body]


def test_validate_defaults_to_the_configs_body_and_takes_another(tmp_path: Path) -> None:
    program = ["--program", "IF_NOT TS1 FORW LEFT", "--config", str(config_file(tmp_path, TWIN)), "--trials", "2"]
    on_twin = CliRunner().invoke(main, ["validate", *program])
    assert on_twin.exit_code == 0, on_twin.output
    assert "on the MuJoCo twin" in on_twin.output
    in_sim = CliRunner().invoke(main, ["validate", *program, "--body", "sim"])
    assert in_sim.exit_code == 0, in_sim.output
    assert "on the MuJoCo twin" not in in_sim.output


def test_an_unknown_validation_body_is_one_line(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["validate", "--program", "IF_NOT TS1 FORW LEFT", "--config",
                                       str(config_file(tmp_path, "robot")), "--trials", "2"])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and "evolution.validation.body" in lines[0], result.output
