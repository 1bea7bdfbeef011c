"""Validation: fresh seeds of its own, the same numbers for any workers, honest counts."""

import json

import pytest

from dogbot.config import ExperimentConfig, parse_config
from dogbot.errors import ConfigError
from dogbot.evolve.validation import (
    Counts,
    Episode,
    MazeCounts,
    ValidationResult,
    screen,
    summary,
    validate,
    validation_seed,
)
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import controller_for
from dogbot.vocabulary import sensors_from_index

from .conftest import REPO

# Tables indexed by the six sensor bits. FORW drifts right on a 1 m arc, so in
# the open maze below about half the episodes pass through the goal; the rest
# end dead (FORW repeated too long) or, turning left at walls, out of time.
FORWARD = ("table", ("FORW",) * 64)
TURN_AT_WALLS = ("table", tuple("LEFT" if any(sensors_from_index(i)[:3]) else "FORW" for i in range(64)))


def experiment(name: str) -> Experiment:
    return Experiment.from_config(ExperimentConfig(maze=str(REPO / "mazes" / f"{name}.yaml")))


@pytest.fixture
def open_maze(tmp_path) -> Experiment:
    maze = tmp_path / "open.yaml"
    maze.write_text(
        "name: open\ndescription: goal on the drift arc's edge\nbounds: [400, 240]\nwalls: []\n"
        "start: {x: 40, y: 120, heading: 0}\ngoal: {x: 130, y: 95, radius: 25}\n"
    )
    return Experiment.from_config(ExperimentConfig(maze=str(maze)))


def test_validation_seeds_never_overlap_evolution_or_confirmation_seeds():
    # Evolution and confirmation seeds are uint32 by construction; validation
    # seeds lie above 2**32, so the sets are disjoint for every run seed.
    validation = {validation_seed(s, t) for s in range(4) for t in range(300)}
    assert len(validation) == 4 * 300  # no two validation episodes share noise either
    assert min(validation) >= 2**32
    used = {
        episode_seed(run_seed, generation, trial, stream)
        for run_seed in range(4)
        for generation in range(60)
        for trial in range(10)
        for stream in (0, 1)
    }
    assert max(used) < 2**32
    assert not validation & used


def test_validation_seeds_depend_on_the_validation_seed_only():
    assert [validation_seed(3, t) for t in range(5)] == [validation_seed(3, t) for t in range(5)]
    assert validation_seed(3, 0) != validation_seed(4, 0)


@pytest.mark.parametrize("key", [FORWARD, TURN_AT_WALLS])
def test_validate_counts_what_the_episode_runner_says(open_maze, key):
    result = validate([open_maze], key, 12, seed=5)
    runs = [open_maze.run(controller_for(key), validation_seed(5, t), record=False) for t in range(12)]
    reasons = [r.stop_reason for r in runs]
    assert 0 < reasons.count("goal") < 12  # a mix, so the counts below can go wrong
    assert result.trials == 12
    assert result.successes == reasons.count("goal")
    assert result.dead_share == reasons.count("dead") / 12
    assert result.time_share == reasons.count("time") / 12
    assert result.goal_steps == tuple(r.time for r in runs if r.is_goal)
    assert result.seed == 5 and result.stream == 2
    assert [m.name for m in result.mazes] == ["open"]
    assert result.episodes == ()  # paths only when asked for


def test_validate_is_identical_for_one_and_two_workers(open_maze):
    mazes = [experiment("maze1"), open_maze]
    one = validate(mazes, TURN_AT_WALLS, 5, workers=1, trajectories=True)
    two = validate(mazes, TURN_AT_WALLS, 5, workers=2, trajectories=True)
    assert one == two
    assert one.successes > 0
    assert one.trials == 10 and [m.trials for m in one.mazes] == [5, 5]
    assert all(e.path and len(e.path) == e.steps + 1 for e in one.episodes)


def _counts(successes, trials=10):
    return dict(trials=trials, successes=successes, dead=0, timed_out=trials - successes, goal_steps=(40,) * successes)


def test_a_multi_maze_program_passes_only_when_every_maze_passes():
    mazes = (MazeCounts(**_counts(10), name="a"), MazeCounts(**_counts(7), name="b"))
    result = ValidationResult(**_counts(17, 20), mazes=mazes)
    assert result.rate == 0.85
    assert result.passes(0.7) and not result.passes(0.8)


def test_the_validation_block_is_json_and_says_whether_it_passed(open_maze):
    result = validate([open_maze], FORWARD, 8, seed=1)
    block = json.loads(json.dumps(result.to_json(min_rate=0.9)))
    assert block["trials"] == 8 and block["successes"] == result.successes
    assert block["stream"] == 2 and block["seed"] == 1
    low, high = block["interval"]
    assert low <= block["rate"] <= high
    assert block["passed"] is result.passes(0.9)
    assert block["mazes"][0]["name"] == "open"
    assert f"{result.successes}/8 fresh episodes" in summary(block)


def test_counts_of_episodes():
    episodes = [Episode(0, 1, "goal", 30), Episode(0, 2, "goal", 50), Episode(0, 3, "dead", 51), Episode(0, 4, "time", 100)]
    counts = Counts.of(episodes)
    assert (counts.successes, counts.dead, counts.timed_out) == (2, 1, 1)
    assert counts.mean_steps == 40 and counts.median_steps == 40
    assert Counts.of(episodes[2:]).mean_steps is None


def test_validation_config_defaults_and_bounds():
    config = parse_config({"maze": "m.yaml"}, "c.yaml")
    assert (config.evolution.validation.trials, config.evolution.validation.min_rate) == (100, 0.9)
    with pytest.raises(ConfigError, match="evolution.validation.min_rate"):
        parse_config({"maze": "m.yaml", "evolution": {"validation": {"min_rate": 1.5}}}, "c.yaml")


@pytest.mark.parametrize("min_rate", [0.0, 0.3, 0.5, 0.7, 1.0])
def test_screening_decides_as_the_full_validation_does(open_maze, min_rate):
    full = validate([open_maze], FORWARD, 12)
    assert 0 < full.successes < 12
    passed, episodes = screen([open_maze], FORWARD, 12, min_rate)
    assert (passed is not None) == full.passes(min_rate)
    if passed is not None:
        assert passed == full and episodes == 12
    else:
        # It gives up right after the failure that puts min_rate out of reach.
        outcomes = [e.stop_reason == "goal" for e in validate([open_maze], FORWARD, 12, trajectories=True).episodes]
        failures_allowed = sum(1 for f in range(13) if (12 - f) / 12 >= min_rate) - 1
        fatal = [i for i in range(12) if outcomes[: i + 1].count(False) > failures_allowed][0]
        assert episodes == fatal + 1
