"""One real Dask cluster (two worker processes on loopback) shared by the cluster tests.

Starting it takes a few seconds, so it lives for the whole directory."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import yaml

from dogbot.config import load_config
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="package")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0"
    ) as local:
        yield local


@pytest.fixture(scope="package")
def client(cluster):
    """A client of our own, for looking at and killing workers."""
    distributed = pytest.importorskip("distributed")
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as own:
        own.wait_for_workers(2, timeout=30)
        yield own


def write_config(directory: Path, data: dict) -> Path:
    path = directory / "cluster.yaml"
    path.write_text(yaml.safe_dump({"maze": str(REPO / "mazes" / "maze1.yaml"), **data}))
    return path


@pytest.fixture(scope="package")
def experiment(tmp_path_factory) -> Experiment:
    return Experiment.from_config(load_config(write_config(tmp_path_factory.mktemp("config"), {"seed": 3})))


@pytest.fixture(scope="package")
def keys() -> list:
    """Distinct behaviours of both kinds: truth tables (strict) and token lists (loose)."""
    rng = random.Random(11)
    strict = random_population(make_pset("strict"), 160, 2, 4, rng)
    loose = random_population(make_pset("loose"), 30, 2, 5, rng)
    found = [behaviour_key(t, "strict") for t in strict] + [behaviour_key(t, "loose") for t in loose]
    return list(dict.fromkeys(found))
