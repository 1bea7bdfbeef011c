"""Robust search: racing extra trials, ranking on success rate, lexicase, several mazes,
gait randomisation; every one deterministic and exact under resume."""

from __future__ import annotations

import json
import math
import random

import numpy as np
import pytest

from dogbot.config import load_config
from dogbot.errors import ConfigError
from dogbot.evolve import checkpoint
from dogbot.evolve.family import run_experiment
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import LocalPool
from dogbot.evolve.racing import episode_bounds, evaluate_generation
from dogbot.evolve.scoring import Evaluation, Trial
from dogbot.evolve.selection import lexicase_parents, ranked
from dogbot.experiment import Experiment
from dogbot.gp.controller import controller_for
from dogbot.sim.randomize import episode_gait

from .conftest import REPO, write_config

MAZES = [str(REPO / "mazes" / f"maze{i}.yaml") for i in (1, 2, 3)]


def strip(log):
    return [{k: v for k, v in row.items() if k != "elapsed_s"} for row in log]


def evolution_for(path):
    experiment = run_experiment(load_config(path))  # a maze family's: generation 0's draw
    return Evolution(experiment, LocalPool(experiment, 1))


def assert_resumes_exactly(path, tmp_path, generations=4, cut_at=2):
    """Stepping straight through equals stepping to ``cut_at``, saving, loading and going on."""
    evolution = evolution_for(path)
    whole = evolution.initial_state()
    for _ in range(generations):
        evolution.step(whole)
    cut = evolution.initial_state()
    for _ in range(cut_at):
        evolution.step(cut)
    checkpoint.save(tmp_path / "cp.json", cut)
    resumed = checkpoint.load(tmp_path / "cp.json")
    fresh = evolution_for(path)  # a new process would build everything anew
    for _ in range(generations - cut_at):
        fresh.step(resumed)
    assert strip(resumed.log) == strip(whole.log)
    assert resumed.population == whole.population
    as_json = lambda value: json.loads(json.dumps(value))  # a checkpoint holds lists where a run holds tuples
    assert as_json(resumed.best) == as_json(whole.best)
    return whole


def trial(fitness: float, goal: bool, seed: int = 0) -> Trial:
    terms = {"isGoal": goal, "minDistance": 0.0, "hasObstacle": False, "iskilled": False, "Time": 10}
    return Trial(seed=seed, fitness=fitness, terms=terms, final=(0.0, 0.0, 0.0))


def evaluation(*trials: Trial) -> Evaluation:
    return Evaluation(fitness=sum(t.fitness for t in trials) / len(trials), trials=tuple(trials))


def test_success_rank_puts_reaching_the_goal_first():
    steady = evaluation(trial(100.0, True), trial(100.0, True))
    lucky = evaluation(trial(1100.0, True), trial(-100.0, False))  # best mean, half the successes
    never = evaluation(trial(400.0, False), trial(400.0, False))
    assert ranked([lucky, never, steady], "fitness") == [0, 1, 2]
    assert ranked([lucky, never, steady], "success") == [2, 0, 1]


def test_lexicase_picks_the_best_on_some_case_and_leaves_global_random_alone():
    # Program 0 is best on case 0 alone, program 1 good on both, program 2 never best:
    # lexicase picks 0 when case 0 comes first and 1 otherwise, never 2.
    cases = [(30.0, -10.0), (8.0, 8.0), (0.0, 0.0)]
    evaluations = [evaluation(*(trial(f, False) for f in c)) for c in cases]
    random.seed(123)
    before = random.random()
    random.seed(123)
    picks = lexicase_parents(evaluations, 200, random.Random(5))
    assert random.random() == before  # DEAP's global random is restored
    assert set(picks) == {0, 1} and 60 < picks.count(0) < 140
    assert lexicase_parents(evaluations, 200, random.Random(5)) == picks  # the run's rng decides


def test_lexicase_in_threads_of_one_process_selects_as_alone():
    """Runs in threads of one Dask worker each select by lexicase; DEAP's draws come from the
    global random, which one run seeds for its call. Another run's call must not cut in."""
    import threading

    rng = random.Random(0)
    evaluations = [evaluation(*(trial(rng.uniform(-100, 100), False) for _ in range(6))) for _ in range(60)]
    alone = {seed: lexicase_parents(evaluations, 60, random.Random(seed)) for seed in (1, 2)}
    together: dict[int, list[list[int]]] = {}

    def select(seed: int) -> None:  # many calls, so the two threads' calls overlap
        together[seed] = [lexicase_parents(evaluations, 60, random.Random(seed)) for _ in range(40)]

    threads = [threading.Thread(target=select, args=(seed,)) for seed in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == {seed: [picks] * 40 for seed, picks in alone.items()}


@pytest.mark.parametrize(
    "selection",
    [{"method": "truncation", "rank": "success"}, {"method": "lexicase", "rank": "success"}, {"method": "random"}],
    ids=["truncation-success", "lexicase", "random"],
)
def test_selection_methods_resume_exactly(tmp_path, selection):
    path = write_config(tmp_path, selection=selection, evolution__trials=2, evolution__stop_on_success=False)
    assert_resumes_exactly(path, tmp_path)


def test_lexicase_needs_the_same_trials_for_every_program(tmp_path):
    path = write_config(tmp_path, selection={"method": "lexicase"}, evolution__trials=2, evolution__goal_trials=4)
    with pytest.raises(ConfigError) as error:
        load_config(path)
    assert "lexicase" in error.value.message


def test_goal_trials_go_to_programs_that_reached_the_goal(tmp_path):
    """Maze 2's reference program next to programs that never reach the goal: only it gets
    the extra trials, and without racing it gets all of them."""
    from dogbot.evolve.reference import LEFT_ON_CONTACT, program_key

    path = write_config(tmp_path, maze=MAZES[1], evolution__trials=2, evolution__goal_trials=6)
    experiment = Experiment.from_config(load_config(path))
    good = program_key(LEFT_ON_CONTACT)
    still = program_key(["LEFT"])
    results = evaluate_generation(LocalPool(experiment, 1), experiment, [good, still], {good: 1, still: 1}, 0)
    assert len(results[good].trials) == 6 and len(results[still].trials) == 2
    assert [t.seed for t in results[good].trials[:2]] == [t.seed for t in results[still].trials]


class ScriptedEvaluator:
    """Episode outcomes fixed in advance per program and trial; counts what it is asked.
    A trial scores ``+scale`` at the goal and ``-scale`` elsewhere."""

    def __init__(self, outcomes: dict[str, list[bool]], seeds: list[int], scale: float = 1000.0):
        self.outcomes, self.trial_of = outcomes, {seed: i for i, seed in enumerate(seeds)}
        self.asked: dict[str, int] = dict.fromkeys(outcomes, 0)
        self.scale = scale

    def evaluate(self, keys, seeds, experiment=None):
        results = []
        for key in keys:
            self.asked[key] += len(seeds)
            goals = [self.outcomes[key][self.trial_of[s]] for s in seeds]
            results.append(evaluation(*(trial(self.scale if g else -self.scale, g, s) for g, s in zip(goals, seeds))))
        return results


def test_racing_on_a_custom_fitness_cuts_no_program_early(tmp_path):
    """The paper fitness's bounds do not bound a custom fitness: scored far outside them, a
    program that racing would cut on those bounds may still become a parent. So nothing is
    cut before its trials are done."""
    from dogbot.experiment import episode_seed

    path = write_config(tmp_path, evolution__trials=1, evolution__goal_trials=6, evolution__race=True,
                        gp={"population": 5, "parents": 2, "offspring": 5, "elite": 1})
    experiment = Experiment.from_config(load_config(path))
    experiment.score = lambda result: 0.0  # any custom fitness (the scripted evaluator scores)
    assert episode_bounds(experiment) == (-math.inf, math.inf)
    seeds = [episode_seed(7, 0, t) for t in range(6)]
    outcomes = {"a": [True] * 6, "b": [True] * 6, "e": [True, False, False, False, False, True], "d": [False] * 6}
    scripted = ScriptedEvaluator(outcomes, seeds, scale=1e9)
    evaluate_generation(scripted, experiment, list(outcomes), dict.fromkeys(outcomes, 1), 0)
    assert scripted.asked == {"a": 6, "b": 6, "e": 6, "d": 1}


def test_racing_stops_programs_that_cannot_enter_the_parents(tmp_path):
    """Two parents kept, success ranking, 1 trial for all and up to 6 for those that reached
    the goal. Before each extra trial, a program goes on only if its successes so far plus
    its trials left can still match the second-best sure count (a and b: all successes)."""
    from dogbot.experiment import episode_seed

    path = write_config(tmp_path, evolution__trials=1, evolution__goal_trials=6, evolution__race=True,
                        selection={"rank": "success"}, gp={"population": 5, "parents": 2, "offspring": 5, "elite": 1})
    experiment = Experiment.from_config(load_config(path))
    seeds = [episode_seed(7, 0, t) for t in range(6)]
    outcomes = {
        "a": [True] * 6,
        "b": [True] * 6,
        "c": [True, False, False, True, True, True],
        "d": [False] * 6,
        "e": [True, False, False, False, False, False],
    }
    scripted = ScriptedEvaluator(outcomes, seeds)
    results = evaluate_generation(scripted, experiment, list(outcomes), dict.fromkeys(outcomes, 1), 0)
    # a and b: every trial. d: the first only (it never reached the goal).
    assert scripted.asked["a"] == scripted.asked["b"] == 6 and scripted.asked["d"] == 1
    # e after 4 trials: 1 success, at most 1 + 2 = 3, while a and b are sure of 4: stopped.
    assert scripted.asked["e"] == 4
    # c after 5 trials: 3 successes, at most 3 + 1 = 4, while a and b are sure of 5: stopped.
    assert scripted.asked["c"] == 5
    order = ranked([results[k] for k in outcomes], "success")
    assert order[:2] == [0, 1]  # the same two parents full evaluation would keep
    full = ScriptedEvaluator(outcomes, seeds)
    unraced = Experiment.from_config(load_config(write_config(
        tmp_path, evolution__trials=1, evolution__goal_trials=6, selection={"rank": "success"},
        gp={"population": 5, "parents": 2, "offspring": 5, "elite": 1})))
    complete = evaluate_generation(full, unraced, list(outcomes), dict.fromkeys(outcomes, 1), 0)
    assert ranked([complete[k] for k in outcomes], "success")[:2] == [0, 1]
    assert sum(full.asked.values()) > sum(scripted.asked.values())


def test_racing_counts_duplicate_programs(tmp_path):
    """Three copies of one program fill three parent places: with three parents it alone
    decides the cut."""
    from dogbot.experiment import episode_seed

    path = write_config(tmp_path, evolution__trials=1, evolution__goal_trials=4, evolution__race=True,
                        selection={"rank": "success"}, gp={"population": 4, "parents": 3, "offspring": 4, "elite": 1})
    experiment = Experiment.from_config(load_config(path))
    seeds = [episode_seed(7, 0, t) for t in range(4)]
    outcomes = {"a": [True] * 4, "e": [True, False, False, False]}
    scripted = ScriptedEvaluator(outcomes, seeds)
    evaluate_generation(scripted, experiment, list(outcomes), {"a": 3, "e": 1}, 0)
    assert scripted.asked["e"] < 4
    single = ScriptedEvaluator(outcomes, seeds)
    evaluate_generation(single, experiment, list(outcomes), {"a": 1, "e": 1}, 0)
    assert single.asked["e"] == 4  # one copy of a leaves two places: e may still get one


def test_episode_bounds_hold_the_paper_fitness(tmp_path):
    experiment = Experiment.from_config(load_config(write_config(tmp_path)))
    low, high = episode_bounds(experiment)
    assert high == pytest.approx(20000 + 200000 + 50000)
    start = 200.0  # maze 1: the goal 200 cm from the start in a straight line
    assert low == pytest.approx(20000 - 1000 * start - 50000 - 100000 - 100 * 1000, abs=1000)


def test_racing_run_resumes_exactly(tmp_path):
    path = write_config(tmp_path, maze=MAZES[1], evolution__trials=2, evolution__goal_trials=5, evolution__race=True,
                        selection={"rank": "success"}, evolution__stop_on_success=False)
    assert_resumes_exactly(path, tmp_path)


def test_several_mazes_run_every_trial_in_each_and_resume_exactly(tmp_path):
    path = write_config(tmp_path, maze=MAZES, evolution__trials=2, evolution__stop_on_success=False,
                        gp={"population": 10, "parents": 8, "offspring": 12, "elite": 2})
    whole = assert_resumes_exactly(path, tmp_path, generations=3, cut_at=1)
    trials = whole.best["evaluation"]["trials"]
    assert [t["maze"] for t in trials] == [0, 1, 2, 0, 1, 2]
    assert len({t["seed"] for t in trials}) == 2


def test_novelty_with_several_mazes_compares_one_position_per_maze(tmp_path):
    path = write_config(tmp_path, maze=MAZES[:2], evolution__trials=2, evolution__stop_on_success=False,
                        selection={"method": "novelty", "k": 3})
    whole = assert_resumes_exactly(path, tmp_path, generations=2, cut_at=1)
    assert all(len(p) == 4 for p in whole.novelty["points"])


def test_multi_maze_run_folder_keeps_a_copy_of_every_maze(tmp_path):
    from dogbot.evolve.run import advance, prepare

    path = write_config(tmp_path, maze=MAZES[:2], evolution__generations=1)
    handle = prepare(path, out=tmp_path / "run")
    advance(handle, workers=1)
    stored = load_config(tmp_path / "run" / "config.yaml")
    assert [p.rsplit("/", 1)[-1] for p in stored.maze_files()] == ["maze-1.yaml", "maze-2.yaml"]
    assert (tmp_path / "run" / "maze-2.yaml").read_bytes() == open(MAZES[1], "rb").read()
    resumed = prepare(None, resume=tmp_path / "run")
    assert [m.name for m in resumed.experiment.mazes] == ["maze1", "maze2"]


def test_randomized_gait_depends_on_the_episode_seed_only(tmp_path):
    base = load_config(write_config(tmp_path)).robot.gait_model()
    a, b = episode_gait(base, 0.1, 0.3, 11), episode_gait(base, 0.1, 0.3, 12)
    assert a == episode_gait(base, 0.1, 0.3, 11) and a != b
    forw = base.motions["FORW"]
    for gait in (a, b):
        assert abs(gait.motions["FORW"].turn / forw.turn - 1) <= 0.3
        assert abs(gait.motions["FORW"].step / forw.step - 1) <= 0.1
        assert gait.motions["FORW"].turn_sd == forw.turn_sd
    assert episode_gait(base, 0.0, 0.0, 11) == base


def test_randomized_episodes_differ_from_calibrated_ones_and_repeat(tmp_path):
    from dogbot.evolve.reference import LEFT_ON_CONTACT, program_key
    from dogbot.evolve.scoring import evaluate_key

    plain = Experiment.from_config(load_config(write_config(tmp_path, maze=MAZES[1])))
    randomized = Experiment.from_config(load_config(write_config(tmp_path, maze=MAZES[1], robot={"randomize": {"turn": 0.3}})))
    key = program_key(LEFT_ON_CONTACT)
    seeds = [1, 2, 3]
    once = evaluate_key(randomized, key, seeds)
    assert evaluate_key(randomized, key, seeds) == once
    assert [t.final for t in evaluate_key(plain, key, seeds).trials] != [t.final for t in once.trials]


def test_the_hall_of_fame_is_the_best_distinct_behaviours_not_a_window_of_copies():
    """45 copies of one behaviour at the top (reproduction makes about 50 of 500) must not crowd out
    the next best behaviours; each behaviour is kept at its smallest copy, the smaller of equals first."""
    from dogbot.evolve.selection import best_distinct

    keys = ["A"] * 45 + [f"B{i}" for i in range(11)] + ["B3"]
    sizes = [9] * 44 + [5] + [7] * 11 + [3]  # A's smallest copy is its last; B3 has a smaller copy at the end
    scores = [(100.0,)] * 45 + [(90.0 - i,) for i in range(11)] + [(87.0,)]
    chosen = best_distinct(keys, sizes, scores, 10)
    assert [keys[i] for i in chosen] == ["A"] + [f"B{i}" for i in range(9)]
    assert chosen[0] == 44 and chosen[4] == 56  # the smallest copies
    tied = best_distinct(["x", "y", "z"], [6, 4, 4], [(1.0,)] * 3, 2)
    assert tied == [1, 2]  # equals: the smaller first, then population order


def test_each_episode_is_one_robot_drawn_from_the_build_spread(tmp_path):
    """A config's build spreads make every episode's means its own robot's, from its seed:
    over many seeds the robots' FORW turns spread by build_turn_sd around the gait's mean,
    a robot keeps its means for the whole episode, and the cycle noise is left as it was."""
    robot = {"gait": {"FORW": {"step": 10.0, "turn": -0.12, "step_sd": 0.0, "turn_sd": 0.0, "build_turn_sd": 0.04}}}
    config = load_config(write_config(tmp_path, robot=robot, maze=MAZES[1]))  # maze 2: it starts in the open
    base = config.robot.gait_model()
    turns = np.array([episode_gait(base, 0.0, 0.0, seed).motions["FORW"].turn for seed in range(4000)])
    assert turns.mean() == pytest.approx(-0.12, abs=0.003)
    assert turns.std() == pytest.approx(0.04, rel=0.06)
    assert episode_gait(base, 0.0, 0.0, 7) == episode_gait(base, 0.0, 0.0, 7)
    # The episode runner's simulator walks the drawn robot: with no cycle noise every FORW
    # cycle of an episode turns by that robot's own turn, and two seeds give two robots.
    experiment = Experiment.from_config(config)
    for seed in (3, 4):
        result = experiment.run(controller_for(("table", ("FORW",) * 64)), seed, record=True)
        free = [b.after.heading - a.after.heading for a, b in zip(result.trajectory, result.trajectory[1:])
                if not any(b.sensors_before) and not any(b.after.sensors)][:3]
        assert free and free == pytest.approx([episode_gait(base, 0.0, 0.0, seed).motions["FORW"].turn] * len(free), abs=1e-6)
    assert episode_gait(base, 0.0, 0.0, 3).motions["FORW"].turn != episode_gait(base, 0.0, 0.0, 4).motions["FORW"].turn
