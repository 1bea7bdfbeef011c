"""dogbot sweep end to end: folders, restart semantics, SIGKILL, Ctrl-C, equality with dogbot evolve."""

from __future__ import annotations

import json
import shlex
import signal
import subprocess
from pathlib import Path

import click
from click.testing import CliRunner

from dogbot.cli import main
from dogbot.evolve.run import advance, prepare

from ..support.runs import log_rows
from ..support.stopping import start_stopped_at, survivors
from .conftest import GENERATIONS, OVERRIDES, SMALL, run_results, sweep_args


def test_sweep_lays_out_one_run_folder_per_config_and_seed(reference, configs):
    for name in ("maze1", "open"):
        for seed in (0, 1):
            folder = reference / name / f"seed-{seed}"
            for file in ("config.yaml", "maze.yaml", "log.csv", "best.json", "checkpoint.json", "fitness.png", "best-path.png"):
                assert (folder / file).stat().st_size > 0, f"{folder}/{file}"
            assert json.loads((folder / "best.json").read_text())["config"]["seed"] == seed
    results = run_results(reference)
    assert [results[f"open/seed-{s}"][0] for s in (0, 1)] == ["solved", "solved"]
    assert [results[f"maze1/seed-{s}"][0] for s in (0, 1)] == ["generations", "generations"]
    assert len(results["maze1/seed-0"][1]) == GENERATIONS + 1
    assert results["maze1/seed-0"][1] != results["maze1/seed-1"][1], "the seed must reach the run"
    manifest = json.loads((reference / "sweep.json").read_text())
    assert manifest["seeds"] == [0, 1]
    assert manifest["configs"] == {"maze1": configs[0], "open": configs[1]}
    assert manifest["overrides"] == {**OVERRIDES, "evolution.generations": GENERATIONS}


def test_a_run_in_a_sweep_is_the_run_dogbot_evolve_makes(reference, configs, tmp_path):
    handle = prepare(configs[0], out=tmp_path / "alone", seed=1, generations=GENERATIONS, overrides=OVERRIDES)
    advance(handle, 1)
    folder = reference / "maze1" / "seed-1"
    assert log_rows(tmp_path / "alone") == log_rows(folder)
    assert json.loads((tmp_path / "alone" / "best.json").read_text()) == json.loads((folder / "best.json").read_text())


def test_second_call_recomputes_nothing(reference, configs):
    stamps = {p: p.stat().st_mtime_ns for p in reference.rglob("*") if p.is_file() and p.name != "sweep.json"}
    result = CliRunner().invoke(main, sweep_args(configs, reference, "--workers", "2", "--quiet"))
    assert result.exit_code == 0, result.output
    assert "(0 run now, 4 already done)" in result.output
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps


def test_more_seeds_extend_the_sweep_and_a_lost_picture_is_redrawn(reference, configs, tmp_path):
    out = tmp_path / "copy"
    subprocess.run(["cp", "-a", str(reference), str(out)], check=True)
    # Killed after the final checkpoint: the pictures, log and best program not yet written.
    (out / "open" / "seed-0" / "best-path.png").unlink()
    (out / "open" / "seed-0" / "log.csv").write_text("generation\n")
    (out / "open" / "seed-0" / "best.json").unlink()
    before = (out / "open" / "seed-0" / "checkpoint.json").read_bytes()
    args = sweep_args(configs[1:], out, "--quiet", "--workers", "1")
    args[args.index("0-1")] = "0-2"
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert (out / "open" / "seed-0" / "best-path.png").exists()
    assert run_results(out)["open/seed-0"] == run_results(reference)["open/seed-0"]
    assert (out / "open" / "seed-0" / "checkpoint.json").read_bytes() == before  # nothing rerun
    assert (out / "open" / "seed-2" / "best.json").exists()
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["seeds"] == [0, 1, 2] and set(manifest["configs"]) == {"maze1", "open"}


def test_other_overrides_in_the_same_sweep_folder_are_refused(reference, configs):
    before = (reference / "sweep.json").read_bytes()
    result = CliRunner().invoke(main, sweep_args(configs, reference, "--set", "gp.offspring=20", "--quiet"))
    assert result.exit_code == 1
    assert result.output.count("\n") == 1
    assert result.output.startswith(f"Error: {reference / 'sweep.json'}: overrides: this sweep was started with")
    assert (reference / "sweep.json").read_bytes() == before


def test_a_run_folder_from_an_edited_config_is_not_resumed(configs, tmp_path):
    out = tmp_path / "s"
    args = sweep_args(configs[1:], out, "--quiet", "--workers", "1")
    assert CliRunner().invoke(main, args).exit_code == 0
    edited = tmp_path / "open.yaml"
    edited.write_text(Path(configs[1]).read_text().replace("open-maze.yaml", str(Path(configs[1]).parent / "open-maze.yaml"))
                      + "episode:\n  max_steps: 50\n")
    result = CliRunner().invoke(main, sweep_args([str(edited)], out, "--quiet"))
    assert result.exit_code == 1
    # The config file moved too: the manifest's name -> file check speaks first.
    assert "configs: config name 'open'" in result.output
    (out / "sweep.json").unlink()
    result = CliRunner().invoke(main, sweep_args([str(edited)], out, "--quiet"))
    assert result.exit_code == 1
    assert result.output.strip() == (f"Error: {out / 'open' / 'seed-0' / 'config.yaml'}: episode.max_steps: differs from "
                                     f"{edited} with this sweep's settings; the config changed since the run began "
                                     "(use another --out)")


def test_sweep_killed_with_sigkill_restarts_to_the_same_results(reference, configs, tmp_path):
    out, pids = tmp_path / "killed", tmp_path / "pids"
    # A worker kills the sweep the moment one of its runs has saved generation 2.
    proc = start_stopped_at(sweep_args(configs, out, "--workers", "2", "--quiet"), 2, "SIGKILL", "parent", pids)
    # Not communicate(): orphans would hold its output pipes open.
    assert proc.wait(timeout=300) == -signal.SIGKILL
    # The workers (and the resource tracker) die with the parent: no orphan goes on writing into the folders.
    assert survivors(pids, 10) == [], "a worker outlived the sweep it belonged to"
    proc.communicate()
    states = [json.loads(c.read_text()) for c in out.glob("*/seed-*/checkpoint.json")]
    assert any(s["generation"] == 2 and not s["finished"] for s in states), "a run should have been stopped mid-way"
    result = CliRunner().invoke(main, sweep_args(configs, out, "--workers", "2", "--quiet"))
    assert result.exit_code == 0, result.output
    assert run_results(out) == run_results(reference)


def sweep_options(argv: list[str]) -> dict:
    """What ``dogbot sweep ARGV`` means to the command line parser (its output mode aside)."""
    command = main.get_command(click.Context(main), "sweep")
    params = command.make_context("sweep", list(argv)).params
    params.pop("quiet")
    return params


def test_ctrl_c_stops_the_workers_and_says_how_to_continue(configs, tmp_path):
    out = tmp_path / "stopped"
    args = ["sweep", configs[0], "--seeds", "0-1", "--out", str(out), "--generations", "200", *SMALL, "--workers", "2"]
    # A worker sends Ctrl-C to the parent alone, which has to pass it on to its workers.
    proc = start_stopped_at(args + ["--quiet"], 1, "SIGINT", "parent")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    line = err.strip()
    assert line.startswith("Error: interrupted; 0 of 2 runs finished") and "\n" not in line
    # The command it gives means the same sweep, the workers the user asked for included.
    again = shlex.split(line.split("Continue with: ", 1)[1])
    assert again[:2] == ["dogbot", "sweep"]
    assert sweep_options(again[2:]) == sweep_options(args[1:])
    states = [json.loads(p.read_text()) for p in out.glob("maze1/seed-*/checkpoint.json")]
    assert states and not any(s["finished"] for s in states)
    assert max(s["generation"] for s in states) >= 1  # the work done before Ctrl-C is kept


def test_a_failing_run_is_reported_and_the_others_finish(configs, tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text(Path(configs[1]).read_text().replace("open-maze.yaml", str(Path(configs[1]).parent / "open-maze.yaml"))
                      + f"init:\n  seed_from: [{tmp_path / 'missing.json'}]\n")
    out = tmp_path / "s"
    result = CliRunner().invoke(main, sweep_args([str(broken), configs[1]], out, "--workers", "2", "--quiet"))
    assert result.exit_code == 1
    assert "4 runs: 2 solved, 0 not solved, 2 failed (2 run now, 0 already done)" in result.output
    error = result.output.strip().splitlines()[-1]
    assert error.split(": ", 1)[0] == "Error" and error.split(": ")[1] in ("broken/seed-0", "broken/seed-1")
    assert f"broken.yaml: init.seed_from[0]: {tmp_path / 'missing.json'} does not exist" in error
    assert "(and 1 more)" in error
    assert error.endswith(f"--out {out} " + " ".join(SMALL) + f" --generations {GENERATIONS} --workers 2")
    assert [s[0] for s in run_results(out).values()] == ["solved", "solved"]


def test_a_worker_killed_outright_is_one_line_with_the_command_to_continue(configs, tmp_path, monkeypatch):
    """A pool's own error (a worker the kernel killed, say for memory) has no run label."""
    from dogbot.study import execute
    from dogbot.study.sweep import SweepResult

    def killed(plan, workers, again, show_progress):  # type: ignore[no-untyped-def]
        return SweepResult(runs=2, computed=1, errors=["1 worker process(es) died (exit codes [-9])"])

    monkeypatch.setattr(execute, "run_local", killed)
    out = tmp_path / "s"
    result = CliRunner().invoke(main, sweep_args([configs[1]], out, "--workers", "1", "--quiet"))
    assert result.exit_code == 1 and "Traceback" not in result.output
    error = result.output.strip().splitlines()[-1]
    assert error.startswith("Error: 1 worker process(es) died (exit codes [-9]); the other runs are saved. "
                            f"Continue with: dogbot sweep {configs[1]} --seeds ")
