"""dogbot sweep --scheduler on a real LocalCluster (worker processes on loopback)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import pytest
from click.testing import CliRunner

from dogbot.cli import main

from .conftest import SMALL, run_results, sweep_args

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=":0") as cluster:
        yield cluster


def test_a_sweep_on_a_cluster_makes_the_runs_a_local_sweep_makes(configs, reference, cluster, tmp_path):
    remote = tmp_path / "remote"
    args = sweep_args(configs, remote, "--quiet", "--scheduler", cluster.scheduler_address)
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert "4 runs: 2 solved, 2 not solved (4 run now, 0 already done)" in result.output
    assert run_results(remote) == run_results(reference)
    stamps = {p: p.stat().st_mtime_ns for p in remote.rglob("checkpoint.json")}
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 0 and "(0 run now, 4 already done)" in again.output
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps


def test_a_scheduler_that_does_not_answer_is_one_error_line(configs, tmp_path, monkeypatch):
    monkeypatch.setattr("dogbot.study.cluster.TIMEOUT_S", 1.0)
    started = time.monotonic()
    result = CliRunner().invoke(main, sweep_args(configs, tmp_path / "s", "--quiet", "--scheduler", "tcp://127.0.0.1:9"))
    assert result.exit_code == 1
    assert result.output == "Error: tcp://127.0.0.1:9: cannot reach the Dask scheduler within 1 s\n"
    assert time.monotonic() - started < 8


def _interrupt_the_sweep_at(generation: int | None, pid_file: str = "") -> None:
    """Run on every worker: once a run there has saved ``generation``, Ctrl-C goes to the
    sweep whose pid is in ``pid_file`` (``None``: undo the patch)."""
    import os
    import time as clock

    from dogbot.evolve import runfolder

    save = getattr(runfolder.RunFolder, "_unpatched_save", runfolder.RunFolder.save)
    runfolder.RunFolder._unpatched_save = save  # type: ignore[attr-defined]
    if generation is None:
        runfolder.RunFolder.save = save  # type: ignore[method-assign]
        return

    def save_then_interrupt(self, state, config, maze):  # type: ignore[no-untyped-def]
        save(self, state, config, maze)
        if state.generation == generation and not state.finished:
            while not os.path.exists(pid_file):  # written right after the sweep starts
                clock.sleep(0.01)
            os.kill(int(open(pid_file).read()), signal.SIGINT)

    runfolder.RunFolder.save = save_then_interrupt  # type: ignore[method-assign]


def test_ctrl_c_stops_the_runs_on_the_workers(configs, cluster, tmp_path):
    out, pid_file = tmp_path / "stopped", tmp_path / "sweep.pid"
    args = ["sweep", configs[0], "--seeds", "0-1", "--out", str(out), "--generations", "300", *SMALL,
            "--quiet", "--scheduler", cluster.scheduler_address]
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        client.run(_interrupt_the_sweep_at, 2, str(pid_file))
        try:
            proc = subprocess.Popen([sys.executable, "-m", "dogbot", *args], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, start_new_session=True)
            side = pid_file.with_suffix(".part")
            side.write_text(str(proc.pid))
            side.replace(pid_file)
            _, err = proc.communicate(timeout=120)
            # The runs on the workers saw the stop event: once their tasks are gone, nothing writes.
            deadline = time.monotonic() + 60
            while any(client.processing().values()):
                assert time.monotonic() < deadline, "runs still going on the workers after Ctrl-C"
                time.sleep(0.05)
        finally:
            client.run(_interrupt_the_sweep_at, None)
    assert proc.returncode == 130, err
    assert err.strip().startswith("Error: interrupted; 0 of 2 runs finished") and "Continue with: dogbot sweep" in err
    states = [json.loads(p.read_text()) for p in out.glob("maze1/seed-*/checkpoint.json")]
    assert states and not any(s["finished"] for s in states)
    assert max(s["generation"] for s in states) < 300
