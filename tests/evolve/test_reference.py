"""The shipped mazes against their reference programs: a hand-written reactive program
reaches the goal on nearly every fresh seed, random programs almost never do.

A few seeds here; benchmarks/bench_reference.py runs the full 100 (and 2000 random programs)."""

from __future__ import annotations

import functools
import random
from pathlib import Path

import pytest

from dogbot.config import load_config
from dogbot.evolve.reference import (
    LEFT_ON_CONTACT,
    REFERENCE_PROGRAMS,
    program_key,
    random_program_rate,
    random_program_rates,
)
from dogbot.evolve.validation import validate
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TRIALS = 20


def experiment(name: str) -> Experiment:
    """The maze under its shipped config (maze 1's has 150 steps)."""
    return Experiment.from_config(load_config(CONFIGS / f"{name}.yaml"))


# With walls that rub (simulator model 4) the references reach the goal in 97 %, 95 % and 98 % of
# the benchmark's 100 seeds in mazes 1-3 (maze 1 at 150 steps, maze 3's start turned from 110 to
# 125 deg), but the feeler follower only in 72 % in the U-turn maze 2
# (docs/reference-programs.md). Redesigning it is part of the generalisation issue ("Search
# that matters"); strict, so the mark goes once it holds.
BELOW_95 = pytest.mark.xfail(strict=True, reason="reference below 95 % in the U-turn maze 2 (model 4)")
FLOOR = {"maze2-uturn": 12}
"""Successes in TRIALS below which a reference program counts as broken; 15 unless given."""


@functools.cache
def reference_successes(name: str) -> int:
    """The reference program's successes in TRIALS fresh episodes of its maze, run once
    for both tests below."""
    return validate([experiment(name)], program_key(REFERENCE_PROGRAMS[name]), TRIALS).successes


@pytest.mark.parametrize("name", [pytest.param(n, marks=BELOW_95) if n == "maze2-uturn" else n
                                  for n in sorted(REFERENCE_PROGRAMS)])
def test_reference_program_reaches_the_goal_on_fresh_seeds(name: str) -> None:
    successes = reference_successes(name)
    assert successes >= TRIALS - 1, f"{name}: {successes}/{TRIALS}"


@pytest.mark.parametrize("name", sorted(REFERENCE_PROGRAMS))
def test_reference_program_solves_its_maze_in_most_episodes(name: str) -> None:
    """Below the goal above, but still the maze's solution: a change that broke the
    program, the maze or the runner would take it far under its measured rate (maze 2's
    U-turn maze: about 72 %)."""
    successes = reference_successes(name)
    assert successes >= FLOOR.get(name, 15), f"{name}: {successes}/{TRIALS}"


@pytest.mark.parametrize("name", sorted(REFERENCE_PROGRAMS))
def test_random_programs_rarely_reach_the_goal(name: str) -> None:
    assert random_program_rate(experiment(name), 150) <= 0.04


@pytest.mark.parametrize("name", ["maze1", "maze2-uturn"])
def test_turning_left_on_every_contact_walks_back_at_the_u_turn(name: str) -> None:
    """Maze 1 and the U-turn maze 2 turn right round a wall's free end with the far wall
    close: a program that turns left on every contact (maze 2's program) turns back there."""
    result = validate([experiment(name)], program_key(LEFT_ON_CONTACT), TRIALS)
    assert result.successes <= 2


# Maze 2 holds such solvers (1.1 % of 10,000 random programs with simulator model 4;
# docs/reference-programs.md): the generalisation issue's target for it is open. Strict, so
# the mark goes once it holds.
HOLDS_SOLVERS = pytest.mark.xfail(strict=True, reason="random populations of these mazes hold solvers")


@pytest.mark.parametrize("name", [pytest.param(n, marks=HOLDS_SOLVERS) if n == "maze2" else n
                                  for n in sorted(REFERENCE_PROGRAMS)])
def test_a_random_population_holds_no_ready_solver(name: str) -> None:
    """The generalisation issue's target: a random initial population of 100 holds a
    program that would pass validation in at most 5 % of seeds, so at most about 0.05 %
    of random programs may be such solvers. None of these 400 may reach the goal in 9 of
    10 fresh episodes. That catches a maze that random programs solve often (maze 2's
    1.1 %), but it does not show the target: at the first maze 1's 0.10 % (a population held a
    solver in 9.5 % of seeds) a sample of 400 holds none two times in three;
    benchmarks/bench_reference.py measures the share on 10,000."""
    _, solvers = random_program_rates(experiment(name), 400, episodes=10)
    assert solvers == 0


def test_random_solver_share_stops_early_without_changing_the_count() -> None:
    """A program's episodes stop once it cannot reach the rate: the share must be what
    running every episode of every program gives, and its first episodes the one-episode rate."""
    # Maze 2 has random programs that reach the goal in 2, 4 and 5 of these 5 episodes, so
    # a threshold of 4 one hit too high would count differently.
    maze, programs, episodes, min_rate = experiment("maze2"), 150, 5, 0.8
    trees = random_population(make_pset("strict"), programs, 2, 4, random.Random(0))
    goals = [[maze.run(controller_for(behaviour_key(tree, "strict")), episode_seed(0, e, i, 3), record=False).is_goal
              for e in range(episodes)] for i, tree in enumerate(trees)]
    first, solvers = random_program_rates(maze, programs, episodes=episodes, min_rate=min_rate)
    assert first == sum(g[0] for g in goals) / programs == random_program_rate(maze, programs)
    assert solvers == sum(sum(g) >= 4 for g in goals) / programs
    # The figure tells programs apart: some pass, some that reached the goal at times do not.
    assert 0 < solvers < sum(any(g) for g in goals) / programs


SHIPPED = Path(__file__).resolve().parents[2] / "programs"


def test_the_shipped_program_files_are_what_the_reference_programs_give_today() -> None:
    """Regenerate them with dogbot.evolve.reference.write_reference_programs when this fails."""
    import json

    from dogbot.evolve.reference import SHIPPED_PROGRAMS, reference_record

    assert sorted(p.stem for p in SHIPPED.glob("*.json")) == sorted(SHIPPED_PROGRAMS)
    # Every shipped config's reference has a file (the wall follower's stay beside them).
    assert {(maze, tuple(REFERENCE_PROGRAMS[maze])) for maze in ("maze1", "maze2", "maze3")} <= {
        (maze, tuple(tokens)) for maze, tokens in SHIPPED_PROGRAMS.values()}
    for name in SHIPPED_PROGRAMS:
        stored = json.loads((SHIPPED / f"{name}.json").read_text())
        fresh = json.loads(json.dumps(reference_record(name)))
        assert {**stored, "dogbot_version": None} == {**fresh, "dogbot_version": None}, name


def test_replay_and_validate_take_a_shipped_program_by_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from click.testing import CliRunner

    from dogbot.cli import main

    monkeypatch.chdir(tmp_path)  # nowhere near the shipped files
    result = CliRunner().invoke(main, ["replay", "maze1-feeler-follower"])
    assert result.exit_code == 0, result.output
    assert "reproduces the stored episode fitness" in result.output
    result = CliRunner().invoke(main, ["validate", "maze2-left-on-contact", "--trials", "5"])
    assert result.exit_code == 0, result.output
    assert "maze2: 5/5 reach the goal" in result.output
    result = CliRunner().invoke(main, ["replay", "maze9-wall-follower"])
    assert result.exit_code == 1
    assert result.output.strip() == ("Error: maze9-wall-follower: no such file, and no shipped program of that name "
                                     "(shipped: maze1-feeler-follower, maze1-wall-follower, maze2-left-on-contact, "
                                     "maze3-feeler-follower, maze3-wall-follower)")
