"""The Dask backend against the local one: same results, a lost worker, a dead address."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import replace

import pytest

pytest.importorskip("distributed")
from distributed import get_task_stream  # noqa: E402

from dogbot.errors import DogbotError  # noqa: E402
from dogbot.evolve.backends import make_evaluator  # noqa: E402
from dogbot.evolve.dask_backend import DaskPool, Payload, worker_experiment  # noqa: E402
from dogbot.evolve.pool import LocalPool
from dogbot.experiment import Experiment, episode_seed  # noqa: E402
from dogbot.interrupt import deferred_interrupts  # noqa: E402

SEEDS = [episode_seed(3, 0, trial) for trial in range(3)]


@pytest.fixture(scope="module")
def local_results(experiment, keys):
    return LocalPool(experiment, 1).evaluate(keys, SEEDS)


def test_same_results_as_local_spread_over_both_workers(cluster, client, experiment, keys, local_results):
    with DaskPool(experiment, cluster.scheduler_address) as evaluator, get_task_stream(client=client) as stream:
        results = evaluator.evaluate(keys, SEEDS)
    assert results == local_results  # exact: every float, term and final pose, in key order
    ours = [task for task in stream.data if task["key"].startswith("dogbot-evaluate-")]
    assert len({task["worker"] for task in ours}) == 2  # the generation was shared, not run in one place


def _kill_at_the_first_chunk(marker: str, pid: int | None = None) -> None:
    """Run on a worker: from now on, as soon as it starts one of our chunks, it
    kills ``pid`` (default: itself) with SIGKILL and leaves ``marker`` behind."""
    from dogbot.evolve import dask_backend

    build = dask_backend.worker_experiment

    def kill_then_build(payload):  # type: ignore[no-untyped-def]
        open(marker, "w").close()
        os.kill(os.getpid() if pid is None else pid, signal.SIGKILL)
        return build(payload)

    dask_backend.worker_experiment = kill_then_build


def test_a_worker_killed_mid_generation_loses_nothing(cluster, client, experiment, keys, local_results, tmp_path):
    pids = client.run(os.getpid)
    victim, pid = sorted(pids.items())[0]
    marker = tmp_path / "died"
    # The victim dies holding one of the generation's chunks, so that chunk must be run again elsewhere.
    client.run(_kill_at_the_first_chunk, str(marker), workers=[victim])
    with DaskPool(experiment, cluster.scheduler_address) as evaluator:
        results = evaluator.evaluate(keys, SEEDS)
    assert marker.exists(), "the victim never got a chunk"
    assert results == local_results
    client.wait_for_workers(2, timeout=30)  # the nanny restarts it (unpatched) for the tests that follow
    assert pid not in client.run(os.getpid).values()


def closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_unreachable_scheduler_is_one_error_line_after_the_timeout(experiment):
    address = f"tcp://127.0.0.1:{closed_port()}"
    started = time.monotonic()
    with pytest.raises(DogbotError) as caught:
        DaskPool(experiment, address, timeout=1.5)
    assert time.monotonic() - started < 6
    message = str(caught.value)
    assert "\n" not in message and message.startswith(f"{address}: cannot reach the Dask scheduler within 1.5 s")
    assert caught.value.__cause__ is None and caught.value.__suppress_context__


def test_make_evaluator_picks_the_backend(cluster, experiment, keys, local_results):
    assert isinstance(make_evaluator(experiment, 1), LocalPool)  # the config says local
    with make_evaluator(experiment, None, backend="dask", address=cluster.scheduler_address) as evaluator:
        assert isinstance(evaluator, DaskPool)
        assert evaluator.evaluate(keys[:5], SEEDS[:1]) == LocalPool(experiment, 1).evaluate(keys[:5], SEEDS[:1])
    with make_evaluator(experiment, 1, address=cluster.scheduler_address) as evaluator:
        assert isinstance(evaluator, DaskPool)  # an address alone (--scheduler) means dask
    with pytest.raises(DogbotError, match="needs a scheduler address"):
        make_evaluator(experiment, None, backend="dask")


def test_empty_generation_submits_nothing(cluster, experiment):
    with DaskPool(experiment, cluster.scheduler_address) as evaluator:
        assert evaluator.evaluate([], SEEDS) == []


def test_a_maze_changed_after_loading_is_refused(tmp_path, experiment):
    maze = tmp_path / "maze.yaml"
    maze.write_bytes(open(experiment.maze.source, "rb").read())
    config = experiment.config.model_copy(update={"maze": str(maze)})
    loaded = Experiment.from_config(config)
    maze.write_text(maze.read_text().replace("radius: 25", "radius: 30"))
    with pytest.raises(DogbotError, match="has changed since the experiment loaded it"):
        Payload.of(loaded)


def test_worker_experiment_is_built_once_per_thread(experiment, tmp_path):
    payload = Payload.of(experiment)
    first = worker_experiment(payload)
    assert worker_experiment(payload) is first
    assert first.maze == experiment.maze and first.maze.sha256 == experiment.maze.sha256
    assert first.maze.source != experiment.maze.source  # rebuilt from the shipped bytes, not the path
    other: list[Experiment] = []
    thread = threading.Thread(target=lambda: other.append(worker_experiment(payload)))
    thread.start()
    thread.join()
    assert other[0] is not first  # each thread has its own simulator
    reseeded = Payload.of(Experiment(experiment.config.model_copy(update={"seed": 4}), experiment.maze))
    assert worker_experiment(reseeded) is not first and worker_experiment(reseeded).config.seed == 4


def test_a_malformed_address_is_one_error_line(experiment):
    with pytest.raises(DogbotError, match=r"^127\.0\.0\.1: not a Dask scheduler address \(missing port number"):
        DaskPool(experiment, "127.0.0.1", timeout=1)


def ours(tasks) -> list[str]:
    return [str(key) for key in tasks if str(key).startswith("dogbot-evaluate-")]


def test_ctrl_c_stops_the_generation_and_cancels_its_tasks(cluster, client, experiment, keys):
    with DaskPool(experiment, cluster.scheduler_address) as evaluator, get_task_stream(client=client) as stream:
        with deferred_interrupts():
            os.kill(os.getpid(), signal.SIGINT)  # deferred: only sets the flag
            with pytest.raises(KeyboardInterrupt):
                evaluator.evaluate(keys * 2, SEEDS)
        deadline = time.monotonic() + 10
        while ours(key for running in client.processing().values() for key in running):
            assert time.monotonic() < deadline, "tasks left running after Ctrl-C"
            time.sleep(0.05)
    # The first chunk to finish raised the interrupt; those running then may finish; the rest never start.
    assert 1 <= len(ours(task["key"] for task in stream.data)) <= 4


def start(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def test_no_workers_then_losing_the_scheduler_are_one_error_line_each(experiment, keys, tmp_path):
    distributed = pytest.importorskip("distributed")
    # A scheduler and worker of their own, started as the README says, since this
    # scheduler dies; both processes are ours and stopped by pid.
    info = tmp_path / "scheduler.json"
    scheduler = start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info))
    worker = None
    try:
        deadline = time.monotonic() + 30
        while not info.exists():
            assert time.monotonic() < deadline, "dask scheduler did not start"
            time.sleep(0.05)
        address = json.loads(info.read_text())["address"]
        # The timeout also bounds connecting, which a loaded machine may not do within 1 s
        # (this test failed once beside two evolution runs); 3 s leaves room, for 2 s more.
        with pytest.raises(DogbotError) as caught:
            DaskPool(experiment, address, timeout=3)
        assert str(caught.value) == f"{address}: the Dask scheduler has no workers after 3 s"
        worker = start("worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard")
        with distributed.Client(address, set_as_default=False, timeout=10) as watcher:
            watcher.wait_for_workers(1, timeout=30)
            # The worker kills the scheduler the moment it starts the generation's first chunk.
            watcher.run(_kill_at_the_first_chunk, str(tmp_path / "killed"), scheduler.pid)
            with DaskPool(experiment, address, timeout=30) as evaluator:  # only bounds connecting here
                with pytest.raises(DogbotError) as caught:
                    evaluator.evaluate(keys, SEEDS)
        assert (tmp_path / "killed").exists()
        assert str(caught.value) == f"{address}: lost the Dask scheduler in the middle of a generation (finished generations are checkpointed)"
    finally:
        for process in (worker, scheduler):
            if process is not None:
                process.kill()
                process.wait()


def test_a_worker_with_other_code_is_refused_in_one_line(cluster, experiment, keys):
    with DaskPool(experiment, cluster.scheduler_address) as evaluator:
        # As if the client ran another commit than the workers.
        evaluator._payload = replace(evaluator._payload, code="0" * 64)
        with pytest.raises(DogbotError) as caught:
            evaluator.evaluate(keys[:4], SEEDS)
    message = str(caught.value)
    assert "runs other dogbot code or library versions than the client" in message and "\n" not in message
    assert f"vs {'0' * 12}" in message
