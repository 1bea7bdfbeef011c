"""The README's Python API examples run as written and do what they say."""

from __future__ import annotations

import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def api_examples() -> list[str]:
    """The ```python blocks of the README's "Python API" section."""
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Python API\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_readme_python_examples_run_and_use_the_custom_fitness(tmp_path: Path) -> None:
    examples = api_examples()
    assert len(examples) == 2
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p)}
    outputs = []
    for code in examples:
        # A test may run the README's text; the library never runs file input.
        done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                              timeout=600)
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    quickstart = tmp_path / "runs" / "quickstart"
    with open(quickstart / "log.csv") as handle:
        generations = [row["generation"] for row in csv.DictReader(handle)]
    assert outputs[0].splitlines()[-1].split()[0] == generations[-1]  # the loop printed the log's rows
    best = json.loads((quickstart / "best.json").read_text())
    assert best["text"] in outputs[0]
    # Every trial of the custom run was scored by the README's function, not the paper's.
    custom = json.loads((tmp_path / "runs" / "custom" / "best.json").read_text())
    for trial in custom["trials"]:
        terms = trial["terms"]
        expected = 1000.0 - terms["Time"] if terms["isGoal"] else -terms["minDistance"]
        assert trial["fitness"] == expected


def test_the_readmes_config_block_gives_the_default_gait_and_gp_settings() -> None:
    """The "Experiment config" block says it lists the defaults: its gait and GP sections must be them."""
    import yaml

    from dogbot.config import ExperimentConfig, RobotConfig

    text = (REPO / "README.md").read_text()
    section = text.split("\n### Experiment config\n", 1)[1]
    block = yaml.safe_load(re.search(r"```yaml\n(.*?)```", section, re.S)[1])  # type: ignore[index]
    assert RobotConfig.model_validate(block["robot"]) == RobotConfig()
    defaults = ExperimentConfig.model_validate({"maze": "maze1"})
    assert defaults.gp.model_dump() == {**defaults.gp.model_dump(), **block["gp"]}
