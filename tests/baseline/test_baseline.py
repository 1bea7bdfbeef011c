"""dogbot baseline: deterministic under a seed, resumable, and a best.json like an evolved one."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from dogbot.baseline.run import advance, prepare
from dogbot.cli import main

pytest.importorskip("gymnasium", reason="the gym extra is not installed (pip install 'dogbot[gym]')")

HAS_SB3 = importlib.util.find_spec("stable_baselines3") is not None
needs_rl = pytest.mark.skipif(not HAS_SB3, reason="the rl extra is not installed (pip install 'dogbot[rl]'): PPO not run")

BUDGETS = {"random": 120, "qlearning": 150, "ppo": 12}
CUT = {"gp.population": 20, "evolution.validation.trials": 10}  # rounds of 20 random tables; a short validation


def outcome(folder: Path) -> dict:
    """The checkpoint without its clock: what a seed must decide."""
    data = json.loads((folder / "checkpoint.json").read_text())
    data.pop("elapsed")
    for row in data["log"]:
        row.pop("elapsed_s")
    return data


def unfinished_hint(folder: Path) -> str:
    """What ``dogbot report`` says about the unfinished run in ``folder``."""
    report = folder.parent / "report.md"
    result = CliRunner().invoke(main, ["report", str(folder), "--out", str(report)])
    assert result.exit_code == 0, result.output
    return next(line for line in report.read_text().splitlines() if "unfinished run, left out" in line)


def run(method: str, out: Path, seed: int = 3, config: str = "maze1") -> Path:
    advance(prepare(method, config, episodes=BUDGETS[method], seed=seed, out=out, overrides=CUT))
    return out


@pytest.mark.parametrize("method", ["random", "qlearning", pytest.param("ppo", marks=needs_rl)])
def test_a_seed_gives_the_same_run(method, tmp_path):
    first, again = run(method, tmp_path / "a"), run(method, tmp_path / "b")
    assert outcome(first) == outcome(again)
    assert outcome(first)["episodes"] <= BUDGETS[method]
    other = run(method, tmp_path / "c", seed=4)
    assert outcome(other)["log"] != outcome(first)["log"]


@pytest.mark.parametrize(("method", "config"), [("random", "maze1"), ("qlearning", "maze1"), ("qlearning", "all-mazes")])
def test_a_stopped_run_resumes_exactly(method, config, tmp_path):
    # seed 4: runs of more than one round (asserted below: unfinished after its first)
    whole = run(method, tmp_path / "whole", seed=4, config=config)

    def stop_after_the_first_round(state, row):
        raise KeyboardInterrupt

    handle = prepare(method, config, episodes=BUDGETS[method], seed=4, out=tmp_path / "cut", overrides=CUT)
    with pytest.raises(KeyboardInterrupt):
        advance(handle, stop_after_the_first_round)
    stopped = outcome(tmp_path / "cut")
    assert stopped["stopped"] and len(stopped["log"]) == 1 and not stopped["finished"]
    assert f"Resume with: `dogbot baseline {method} --resume {tmp_path / 'cut'}`." in unfinished_hint(tmp_path / "cut")
    advance(prepare(method, None, resume=tmp_path / "cut"))
    assert outcome(tmp_path / "cut") == outcome(whole)


@needs_rl
def test_a_stopped_ppo_run_says_it_cannot_resume(tmp_path):
    def stop(state, row):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        advance(prepare("ppo", "maze1", episodes=40, seed=3, out=tmp_path / "p", overrides=CUT), stop)
    result = CliRunner().invoke(main, ["baseline", "ppo", "--resume", str(tmp_path / "p")])
    assert result.exit_code == 1
    assert "cannot resume" in result.output and len(result.output.strip().splitlines()) == 1
    assert f"to start it again, remove {tmp_path / 'p'} or give another --out" in result.output
    assert "(a PPO run cannot resume: remove it and start it again)" in unfinished_hint(tmp_path / "p")
    # Killed outright (kill -9, a crash), the run never marked itself stopped: still refused,
    # where resuming would start an untrained PPO at the old episode count.
    checkpoint = tmp_path / "p" / "checkpoint.json"
    checkpoint.write_text(json.dumps({**json.loads(checkpoint.read_text()), "stopped": False}))
    killed = CliRunner().invoke(main, ["baseline", "ppo", "--resume", str(tmp_path / "p")])
    assert killed.exit_code == 1 and "cannot resume" in killed.output


def test_a_run_stopped_before_its_first_round_resumes_as_a_new_one(tmp_path):
    whole = run("qlearning", tmp_path / "whole")
    prepare("qlearning", "maze1", episodes=BUDGETS["qlearning"], seed=3, out=tmp_path / "cut", overrides=CUT)
    checkpoint = tmp_path / "cut" / "checkpoint.json"  # as Ctrl-C leaves it in round 0: no learner state yet
    checkpoint.write_text(json.dumps({**json.loads(checkpoint.read_text()), "stopped": True}))
    result = CliRunner().invoke(main, ["baseline", "qlearning", "--resume", str(tmp_path / "cut"), "--quiet"])
    assert result.exit_code == 0, result.output
    assert outcome(tmp_path / "cut") == outcome(whole)


def test_ctrl_c_while_a_round_is_screened_does_not_count_the_round_twice(monkeypatch, tmp_path):
    """The round's episodes are counted when it closes; stopped during its screening, the resumed
    run plays the round again, and must end as the run that was never stopped."""
    from dogbot.evolve.robustness import StoppingRule

    whole = run("random", tmp_path / "whole", seed=3, config="maze2")  # seed 3: a table reaches the goal
    real, calls = StoppingRule.screen, []

    def interrupted_once(self, state, key, generation):
        calls.append(generation)
        if len(calls) == 1:
            raise KeyboardInterrupt
        return real(self, state, key, generation)

    monkeypatch.setattr(StoppingRule, "screen", interrupted_once)
    handle = prepare("random", "maze2", episodes=BUDGETS["random"], seed=3, out=tmp_path / "cut", overrides=CUT)
    with pytest.raises(KeyboardInterrupt):
        advance(handle)
    assert calls, "no candidate was screened: the test needs a seed whose tables reach the goal"
    stopped = outcome(tmp_path / "cut")
    assert stopped["episodes"] == sum(row["evaluations"] for row in stopped["log"])
    advance(prepare("random", None, resume=tmp_path / "cut"))
    assert outcome(tmp_path / "cut") == outcome(whole)


@pytest.mark.parametrize("method", ["qlearning", pytest.param("ppo", marks=needs_rl)])
def test_a_learner_trains_in_every_maze_of_a_multi_maze_config(method, monkeypatch, tmp_path):
    from dogbot.envs import MazeEnv

    real, mazes = MazeEnv.reset, []

    def spy(self, *, seed=None, options=None):
        mazes.append((options or {}).get("maze", 0))
        return real(self, seed=seed, options=options)

    monkeypatch.setattr(MazeEnv, "reset", spy)
    run(method, tmp_path / "r", config="all-mazes")
    assert set(mazes) == {0, 1, 2}


@pytest.mark.parametrize("method", ["random", "qlearning", pytest.param("ppo", marks=needs_rl)])
def test_the_best_program_validates_replays_and_builds_a_brain_image(method, tmp_path):
    out = tmp_path / "run"
    result = CliRunner().invoke(main, ["baseline", method, "maze1", "--episodes", str(BUDGETS[method]), "--seed", "3",
                                       "--out", str(out), "--quiet", "--set", "evolution.validation.trials=20"])
    assert result.exit_code == 0, result.output
    record = json.loads((out / "best.json").read_text())
    assert record["method"] == method and record["typing"] == "strict"
    stored = record["validation"]
    validated = CliRunner().invoke(main, ["validate", str(out / "best.json")])
    assert validated.exit_code == 0, validated.output
    assert f"reproduces the record's validation ({stored['successes']}/{stored['trials']})" in validated.output
    replayed = CliRunner().invoke(main, ["replay", str(out / "best.json")])
    assert "reproduces the stored episode fitness" in replayed.output, replayed.output
    built = CliRunner().invoke(main, ["flash-brain", str(out / "best.json"), "--build-only", "--out", str(tmp_path / "b")])
    assert built.exit_code == 0, built.output
    assert (tmp_path / "b" / "brain.s19").read_text().startswith("S0")
    report = CliRunner().invoke(main, ["report", str(out), "--out", str(tmp_path / "report.md")])
    assert report.exit_code == 0, report.output
    row = next(line for line in (tmp_path / "report.md").read_text().splitlines() if line.startswith(f"| maze1 {method} | 1 |"))
    name = {"random": "random tables", "qlearning": "Q-learning", "ppo": "PPO"}[method]
    assert f"| {name} |" in row and "| GP |" not in row  # the search column names the method


def test_a_missing_extra_is_one_line_naming_it(monkeypatch, tmp_path):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "stable_baselines3" else real(name, *a))
    result = CliRunner().invoke(main, ["baseline", "ppo", "maze1", "--out", str(tmp_path / "x")])
    assert result.exit_code == 1
    assert result.output.strip() == "Error: dogbot baseline ppo needs stable_baselines3 (not installed): pip install 'dogbot[rl]'"
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("method", ["random", "qlearning"])
def test_a_family_run_scores_each_round_in_its_draw_and_validates_in_the_test_mazes(method, tmp_path):
    """On a maze family: the same run for a seed, every round's program scored in the mazes
    evolution's generation of that number draws, and best.json validated in the test mazes,
    which validate reproduces."""
    from dogbot.config import load_config
    from dogbot.evolve.family import generation_seeds
    from dogbot.evolve.validate_command import validate_command

    from ..evolve.test_family import family_config

    config = family_config(tmp_path)
    budgets = {"random": 42, "qlearning": 40}  # one round each: the family paths, not learning
    first, again = tmp_path / "a", tmp_path / "b"
    for out in (first, again):
        advance(prepare(method, config, episodes=budgets[method], seed=3, out=out, overrides={"gp.population": 7}))
    assert outcome(first) == outcome(again)
    state = json.loads((first / "checkpoint.json").read_text())
    stored = load_config(first / "config.yaml")
    assert state["best"]["mazes"] == generation_seeds(stored, state["best"]["generation"])
    best = json.loads((first / "best.json").read_text())
    assert best["maze"]["seeds"] == state["best"]["mazes"]
    assert len(best["validation"]["mazes"]) == best["validation"]["family"]["mazes"] == stored.evolution.validation.mazes == 3
    lines: list[str] = []
    validate_command(str(first / "best.json"), echo=lines.append)
    assert lines[-1].startswith("reproduces the record's validation (")


def test_the_run_folder_config_names_the_command_that_made_it(tmp_path):
    header = (run("qlearning", tmp_path / "q") / "config.yaml").read_text().splitlines()[0]
    assert header.startswith("# Resolved by dogbot baseline qlearning: every default filled in")


@pytest.mark.parametrize(("method", "config"), [("random", "all-mazes"), ("qlearning", "all-mazes"),
                                                ("random", "family")])
def test_a_round_counts_every_scoring_episode_in_every_maze(method, config, tmp_path):
    """A table is scored on evolution.trials episodes in each of the round's mazes; the count
    (which the budget and Koza's E rest on) holds them all, as evolution's evaluations do."""
    from dogbot.config import load_config

    from ..evolve.test_family import family_config

    budget = BUDGETS[method]
    if config == "family":  # two generated mazes a round; long episodes, so one round
        config, budget = str(family_config(tmp_path)), 40
    advance(prepare(method, config, episodes=budget, seed=3, out=tmp_path / "r", overrides=CUT))
    state, stored = outcome(tmp_path / "r"), load_config(tmp_path / "r" / "config.yaml")
    scored = len(state["best"]["evaluation"]["trials"])  # one table's scoring, every maze
    assert scored == stored.evolution.trials * stored.mazes_per_evaluation > stored.evolution.trials
    first = state["log"][0]["evaluations"]
    if method == "random":
        assert first == 20 * scored
    else:
        assert first == min(100, budget - scored) + scored  # a round's training, then its scoring
    assert state["episodes"] == sum(row["evaluations"] for row in state["log"]) <= budget


def test_resuming_an_evolution_run_as_a_baseline_points_to_evolve(tmp_path):
    out = tmp_path / "gp"
    evolved = CliRunner().invoke(main, ["evolve", "maze1", "--out", str(out), "--generations", "0", "--quiet",
                                        "--set", "gp.population=8", "--set", "gp.parents=6", "--set", "gp.offspring=8",
                                        "--set", "gp.elite=2", "--set", "evolution.validation.trials=5"])
    assert evolved.exit_code == 0, evolved.output
    result = CliRunner().invoke(main, ["baseline", "random", "--resume", str(out)])
    assert result.exit_code == 1
    assert result.output == (f"Error: {out / 'checkpoint.json'}: holds an evolution run, not a baseline: "
                             f"dogbot evolve --resume {out}\n")



@needs_rl
def test_a_ppo_round_trains_eight_episodes_for_each_maze_it_is_scored_in(tmp_path):
    """On all three mazes a scoring runs 2 episodes in each; a round of one rollout (8 episodes)
    would spend over 40 % of the budget scoring, so a round goes on until 24 training episodes
    have ended."""
    from dogbot.baseline.ppo import N_ENVS

    advance(prepare("ppo", "all-mazes", episodes=80, seed=3, out=tmp_path / "r", overrides=CUT))
    state = outcome(tmp_path / "r")
    scored = len(state["best"]["evaluation"]["trials"])
    assert scored == 6
    rows = state["log"] if state["finished"] == "solved" else state["log"][:-1]  # the last may be cut by the budget
    assert rows and all(row["evaluations"] - scored >= N_ENVS * 3 for row in rows)
    single = run("ppo", tmp_path / "one", config="maze1")  # one rollout a round, as before
    assert all(row["evaluations"] - 3 < 2 * N_ENVS for row in outcome(single)["log"])  # maze1: 3 trials


def test_ctrl_c_in_the_final_validation_leaves_the_run_finished_and_resumable(monkeypatch, tmp_path):
    """105 episodes: one round of 100 trained and 3 scored leaves 2, too few for another, so training
    ends inside the learner. That end is saved before the best's validation: a Ctrl-C there resumes
    into the validation (a PPO run, whose learner cannot resume, would otherwise be lost)."""
    import dataclasses

    import dogbot.baseline.run as baseline_run
    from dogbot.baseline.state import can_resume, load

    # (seed 4: a run that ends by its budget, not solved, with the shipped gait)
    advance(prepare("qlearning", "maze1", episodes=105, seed=4, out=tmp_path / "whole", overrides=CUT))

    def interrupted(handle):
        raise KeyboardInterrupt

    monkeypatch.setattr(baseline_run, "_validate_best", interrupted)
    with pytest.raises(KeyboardInterrupt):
        advance(prepare("qlearning", "maze1", episodes=105, seed=4, out=tmp_path / "cut", overrides=CUT))
    state = load(tmp_path / "cut" / "checkpoint.json")
    assert (state.finished, state.episodes) == ("budget", 103)
    assert can_resume(dataclasses.replace(state, method="ppo"))
    monkeypatch.undo()
    advance(prepare("qlearning", None, resume=tmp_path / "cut"))
    assert outcome(tmp_path / "cut") == outcome(tmp_path / "whole")


@pytest.mark.parametrize("method, refused", [("qlearning", True), ("random", False)])
def test_a_budget_of_one_scoring_leaves_a_learner_nothing_to_train_in(tmp_path, method, refused):
    result = CliRunner().invoke(main, ["baseline", method, "maze1", "--episodes", "3", "--out", str(tmp_path / "r"), "-q"])
    if refused:
        assert (result.exit_code, result.output) == (
            1, "Error: --episodes: 3 episodes leave a qlearning run none to train in after its one scoring (3 episodes): "
               "give more\n")
        assert not (tmp_path / "r").exists()
    else:  # random tables are only scored: one scoring is a run
        assert result.exit_code == 0, result.output
        assert (tmp_path / "r" / "best.json").is_file()


def test_a_baseline_run_the_simulator_changed_under_is_refused_on_resume(tmp_path):
    folder = run("random", tmp_path / "run")
    checkpoint = folder / "checkpoint.json"
    checkpoint.write_text(json.dumps({**json.loads(checkpoint.read_text()), "simulator_model": 3}))
    result = CliRunner().invoke(main, ["baseline", "random", "--resume", str(folder), "--quiet"])
    assert (result.exit_code, result.output) == (1, (
        f"Error: {checkpoint}: simulator_model: made with simulator model 3, this is model 4: resumed, its "
        "generations would walk other trajectories; resume it with the dogbot that made it\n"))
    # Reporting it only reads its figures: any model's run is reported.
    reported = CliRunner().invoke(main, ["report", str(folder), "--out", str(tmp_path / "report.md")])
    assert reported.exit_code == 0, reported.output
    assert "unreadable" not in (tmp_path / "report.md").read_text()
