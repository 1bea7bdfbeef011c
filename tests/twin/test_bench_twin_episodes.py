"""benchmarks/bench_twin_episodes.py runs in its --quick mode, and its key figure is last."""

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_quick_benchmark_runs_and_ends_with_the_validation_time() -> None:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run([sys.executable, str(REPO / "benchmarks" / "bench_twin_episodes.py"), "--quick"],
                          capture_output=True, text=True, env=env, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[-1].startswith("twin validation, 2 episodes on 2 workers: ")
    assert any(line.startswith("simulator, 2 episodes: ") for line in lines)
