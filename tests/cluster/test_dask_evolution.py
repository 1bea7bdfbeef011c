"""A whole small evolution on the cluster writes what a local run writes."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("distributed")

from dogbot.evolve.run import advance, prepare  # noqa: E402

from ..support.runs import log_rows  # noqa: E402
from .conftest import write_config  # noqa: E402

SMALL = {"gp.population": 12, "gp.parents": 10, "gp.offspring": 16, "gp.elite": 3, "evolution.generations": 2,
         "evolution.validation.trials": 10, "evolution.stop_on_success": False}  # all generations, whatever the gait


def test_dask_run_writes_the_local_runs_log_and_best(cluster, tmp_path):
    config = write_config(tmp_path, {"seed": 5})
    advance(prepare(config, out=tmp_path / "local", overrides=SMALL), workers=1)
    advance(prepare(config, out=tmp_path / "dask", overrides=SMALL), scheduler=cluster.scheduler_address)
    local, dask = log_rows(tmp_path / "local"), log_rows(tmp_path / "dask")
    assert [row["generation"] for row in local] == ["0", "1", "2"]
    assert dask == local
    for name in ("best.json", "hall_of_fame.json"):
        assert json.loads((tmp_path / "dask" / name).read_text()) == json.loads((tmp_path / "local" / name).read_text())


def test_evolve_command_with_scheduler_matches_local(cluster, tmp_path):
    from click.testing import CliRunner

    from dogbot.cli import main

    config = write_config(tmp_path, {"seed": 6})
    sets = [arg for key, value in SMALL.items() for arg in ("--set", f"{key}={value}")]
    local = CliRunner().invoke(main, ["evolve", str(config), "--out", str(tmp_path / "l"), "--workers", "1", "--quiet", *sets])
    remote = CliRunner().invoke(
        main, ["evolve", str(config), "--out", str(tmp_path / "d"), "--scheduler", cluster.scheduler_address, "--quiet", *sets]
    )
    assert local.exit_code == 0 and remote.exit_code == 0, remote.output
    assert log_rows(tmp_path / "d") == log_rows(tmp_path / "l")


FAMILY = {"maze": {"cols": 3, "rows": 3, "train": [0, 999], "test": [1000, 1999], "per_generation": 2},
          "episode": {"max_steps": 120, "steps_per_metre": 40}, "seed": 2}


@pytest.mark.parametrize("mazes", ["family", "two files"])
def test_dask_runs_a_family_and_a_multi_maze_config_as_the_local_pool(cluster, tmp_path, mazes):
    import yaml

    from .conftest import REPO

    data = FAMILY if mazes == "family" else {"maze": [str(REPO / "mazes" / "maze1.yaml"), str(REPO / "mazes" / "maze2.yaml")]}
    config = tmp_path / "c.yaml"
    config.write_text(yaml.safe_dump({**data, "evolution": {"validation": {"trials": 3, "mazes": 2}}}))
    advance(prepare(config, out=tmp_path / "local", overrides=SMALL), workers=1)
    advance(prepare(config, out=tmp_path / "dask", overrides=SMALL), scheduler=cluster.scheduler_address)
    assert log_rows(tmp_path / "dask") == log_rows(tmp_path / "local")
    for name in ("best.json", "hall_of_fame.json"):
        assert json.loads((tmp_path / "dask" / name).read_text()) == json.loads((tmp_path / "local" / name).read_text())
