"""A ``kill -9`` of ``dogbot evolve`` or ``dogbot validate`` leaves no worker and no resource tracker behind."""

import signal

from ..support.stopping import start_stopped_at, survivors
from .conftest import write_config

GONE_WITHIN_S = 10  # they go at once; the margin is for a loaded machine


def left_after_kill(args, at, pids):
    """Run ``dogbot ARGS`` until the hook SIGKILLs it at ``at``; its processes still running shortly after."""
    proc = start_stopped_at(args, at, "SIGKILL", "self", pids)
    # Not communicate(): orphans would hold its output pipes open.
    assert proc.wait(timeout=300) == -signal.SIGKILL
    recorded = list(pids.iterdir())
    left = survivors(pids, GONE_WITHIN_S)
    proc.communicate()
    assert len(recorded) == 4, "the command, the resource tracker and two workers"
    return left


def test_workers_of_a_killed_evolution_exit(tmp_path):
    config = write_config(tmp_path, evolution__generations=20, evolution__stop_on_success=False)
    args = ["evolve", str(config), "--out", str(tmp_path / "run"), "--workers", "2", "--quiet"]
    assert left_after_kill(args, 1, tmp_path / "pids") == []


def test_workers_of_a_killed_validation_exit(best_json, tmp_path):
    args = ["validate", str(best_json), "--workers", "2", "--trials", "50"]
    assert left_after_kill(args, "validation", tmp_path / "pids") == []
