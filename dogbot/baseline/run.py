"""A baseline run: a method learns a 64-entry table in rounds, judged as evolution judges its programs.

Every round ends with programs scored on the config's ``evolution.trials``
episodes (the round's common noise seeds, ``episode_seed(seed, round, trial)``,
as a generation's). The best by ``selection.rank`` is kept; a program that
reached the goal in all its trials is a candidate, screened on fresh seeds by
evolution's own stopping rule (``dogbot.evolve.robustness``), and with
``evolution.stop_on_success`` the first that passes ends the run, "solved".
Otherwise the run ends when its episode budget is spent. Episodes count every
training and scoring episode, not validation: evolution's ``evaluations``.
The best program then gets its full validation block, as an evolved one does.

On a maze family the learners train in the family's training mazes (the
Gymnasium environment draws one per episode), round r is scored in the mazes
generation r of evolution would draw, and validation runs in the family's test
mazes, as for an evolved program.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from dogbot.atomic import write_json
from dogbot.config import ExperimentConfig, GPConfig, load_config
from dogbot.errors import ConfigError, DogbotError
from dogbot.evolve.family import (GenerationDraws, check_test_mazes, entry_experiment, generation_seeds, min_mazes,
                                  run_experiment, validation_experiments)
from dogbot.evolve.robustness import StoppingRule, key_json
from dogbot.evolve.validation import DEFAULT_VALIDATION_SEED, validate
from dogbot.evolve.runfolder import RunFolder
from dogbot.evolve.scoring import Evaluation, evaluate_key
from dogbot.evolve.selection import best_first, entry_rank_key
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.primitives import make_pset
from dogbot.gp.table import Table, table_tokens
from dogbot.gp.text import to_text
from dogbot.gp.tokens import from_tokens
from dogbot.baseline import state as checkpoint
from dogbot.baseline.state import METHODS, BaselineState
from dogbot.resources import resolve_config
from dogbot.viz.run import path_plot

Scored = tuple[Table, Evaluation]
EndRound = Callable[[int, Sequence[Scored]], bool]
"""Called by a learner after each round with the episodes it ran and its scored tables; True: stop."""

TRAINING_METHODS = ("qlearning", "ppo")  # they train in episodes of their own; random tables are only scored
LEARNING_STREAM = 4  # episode_seed stream of training episodes (0 scoring, 1 confirmation, 2 validation, 3 random programs)


class Learner(Protocol):
    def run(self, state: BaselineState, end_round: EndRound) -> None:
        """Train in rounds from ``state`` until ``end_round`` says stop or the budget is spent."""

    def to_json(self) -> dict[str, Any] | None:
        """The state to resume from at a round's end (None: this method cannot resume)."""


def round_seeds(config: ExperimentConfig, round_: int) -> list[int]:
    """The scoring seeds of a round: a generation's."""
    return [episode_seed(config.seed, round_, t) for t in range(config.evolution.trials)]


def score(rounds: GenerationDraws, table: Table, round_: int) -> Scored:
    """A table scored on round ``round_``'s seeds, in the mazes generation ``round_`` of evolution
    is evaluated in (``rounds``: the run's draws)."""
    return table, evaluate_key(rounds(round_), ("table", table), round_seeds(rounds.experiment.config, round_))


def scoring_episodes(config: ExperimentConfig) -> int:
    """The episodes one table's scoring runs: ``evolution.trials`` in each maze a generation's
    program is evaluated in (a family's ``per_generation``, or the maze files)."""
    return config.evolution.trials * config.mazes_per_evaluation


def training_mazes(experiment: Experiment) -> int:
    """How many mazes a training episode chooses among: the config's maze files (a family's
    environment draws its one maze per reset itself)."""
    return 1 if experiment.config.family is not None else len(experiment.mazes)


def training_env(experiment: Experiment, reward_scale: float, first_maze: int = 0):  # type: ignore[no-untyped-def]
    """The Gymnasium environment a learner trains in, on bodies of its own: for a family one of
    its training mazes per episode (drawn from the reset's seed); for several maze files each
    in turn from ``first_maze``, unless a reset names one; else the run's maze."""
    from dogbot.envs import MazeEnv, MazesInTurn

    if experiment.config.family is not None:
        return MazeEnv(config=experiment.config, reward_scale=reward_scale)
    env = MazeEnv(experiment=experiment, reward_scale=reward_scale)
    mazes = training_mazes(experiment)
    return env if mazes == 1 else MazesInTurn(env, mazes, first_maze)


def make_learner(method: str, experiment: Experiment, state: BaselineState) -> Learner:
    """The method's learner, resumed from ``state.learner`` when it has one."""
    if method == "random":
        from dogbot.baseline.random_tables import RandomTables

        return RandomTables(experiment, state.learner)
    if method == "qlearning":
        from dogbot.baseline.qlearning import QLearning

        return QLearning(experiment, state.learner)
    from dogbot.baseline.ppo import PPOLearner

    return PPOLearner(experiment, state.learner)


def nominal_budget(config: ExperimentConfig) -> int:
    """The episodes evolution's run of this config would spend without a stop, a cache or goal trials:
    (population + generations x offspring) x trials x the mazes each trial runs in (a family's
    per_generation, or the maze files). The baselines' default, for equal budgets."""
    gp = config.gp
    programs = gp.population + config.evolution.generations * gp.offspring
    return programs * config.evolution.trials * config.mazes_per_evaluation


def entry(config: ExperimentConfig, table: Table, evaluation: Evaluation, round_: int,
          mazes: Sequence[int] | None = None) -> dict[str, Any]:
    """A table as evolution's entry: its smallest strict program, tokens and text."""
    tokens = table_tokens(table)
    tree = from_tokens(tokens, make_pset("strict"), max(config.gp.max_depth, 7), "table")
    record = {"program": tokens, "text": to_text(tree), "size": len(tree), "generation": round_,
              "evaluation": evaluation.to_json()}
    if config.family is not None:
        record["mazes"] = list(mazes or ())  # the trials' mazes: the round's draw
    return record


def baseline_config(config: ExperimentConfig) -> ExperimentConfig:
    """The config as a baseline stores it: strict typing (a table is a strict program), and deep
    enough for any table's program (7 levels), so best.json loads wherever an evolved one does."""
    gp = GPConfig.model_validate({**config.gp.model_dump(), "typing": "strict",
                                  "max_depth": max(config.gp.max_depth, 7)})
    return config.model_copy(update={"gp": gp, "init": config.init.model_copy(update={"seed_from": []})})


@dataclass
class Handle:
    folder: RunFolder
    config: ExperimentConfig
    experiment: Experiment
    state: BaselineState
    new: bool = False


def prepare(method: str, config_file: str | Path | None, *, episodes: int | None = None, seed: int | None = None,
            out: str | Path | None = None, resume: str | Path | None = None,
            overrides: dict[str, Any] | None = None) -> Handle:
    """A new baseline run of ``method`` on a config, or the stopped run in ``resume``."""
    if resume is not None:
        folder = RunFolder(Path(resume))
        config = load_config(folder.config_file)
        state = checkpoint.load(folder.checkpoint)
        if state.method != method:
            raise ConfigError(f"holds a {state.method} run, not {method}", source=folder.path)
        for name, entry in (("best", state.best), ("solved", state.solved)):  # a damaged file: one line now
            if entry is not None:
                from_tokens(entry["program"], make_pset("strict"), max(config.gp.max_depth, 7), folder.checkpoint,
                            key=f"{name}.program")
        if not checkpoint.can_resume(state):
            raise ConfigError(f"this {method} run was stopped at {state.episodes} episodes and cannot resume "
                              f"(its learner keeps no state on disk); {restart_advice(folder.path)}", source=folder.path)
        return Handle(folder, config, run_experiment(config, str(folder.config_file)), state)
    if method not in METHODS:
        raise ConfigError(f"unknown method {method!r}; expected one of {', '.join(METHODS)}", source="METHOD")
    assert config_file is not None
    config_file = resolve_config(config_file)
    extra = dict(overrides or {})
    if seed is not None:
        extra["seed"] = seed
    config = baseline_config(load_config(config_file, extra))
    check_test_mazes(config, config_file, set(overrides or ()))  # before training: it is needed only at the end
    experiment = run_experiment(config, str(config_file))  # a family: generation 0's draw
    budget = episodes if episodes is not None else nominal_budget(config)
    scoring = scoring_episodes(config)
    if budget < scoring:
        raise ConfigError(f"{budget} episodes cannot score one program on evolution.trials = "
                          f"{config.evolution.trials} in {config.mazes_per_evaluation} maze(s)", source="--episodes")
    if budget == scoring and method in TRAINING_METHODS:
        raise ConfigError(f"{budget} episodes leave a {method} run none to train in after its one scoring "
                          f"({scoring} episodes): give more", source="--episodes")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    folder = RunFolder(Path(out) if out is not None else Path("runs") / f"{config.name}-{method}-{config.seed}-{stamp}")
    folder.check_new()
    state = BaselineState(method=method, budget=budget)
    try:
        stored = folder.create(config, experiment.mazes, f"dogbot baseline {method}")
        checkpoint.save(folder.checkpoint, state)
    except BaseException:
        folder.discard()
        raise
    if config.family is not None:  # its experiment keeps the draw, which the stored config leaves out
        return Handle(folder, stored, experiment, state, new=True)
    here = stored.with_mazes([m.source for m in experiment.mazes])
    return Handle(folder, here, Experiment(here, experiment.maze, experiment.others), state, new=True)


def restart_advice(folder: Path) -> str:
    """What to do with a run that cannot resume: its folder holds a run, so a new one needs it gone."""
    return f"to start it again, remove {folder} or give another --out"


Reporter = Callable[[BaselineState, dict[str, Any]], None]


def advance(handle: Handle, report: Reporter | None = None) -> BaselineState:
    """Run rounds until the run is solved or its budget spent; checkpoint after each round.
    Ctrl-C loses at most the round in progress (a method that cannot resume loses the run)."""
    state, config = handle.state, handle.config
    if not state.finished:
        stopping = StoppingRule(validation_experiments(handle.experiment), config.evolution.validation,
                                min_mazes(config))
        # The learner's own experiment: a round's scoring never shares a simulator with its training.
        learner = make_learner(state.method, run_experiment(config), state)
        started = time.perf_counter()
        elapsed_before = state.elapsed

        def end_round(episodes: int, scored: Sequence[Scored]) -> bool:
            # Ctrl-C while the round's candidates are screened leaves the state as the round
            # found it: the resumed run plays the round again and must not count it twice.
            before = (state.episodes, state.best, state.solved, state.finished)
            try:
                row = _close_round(handle, stopping, state, episodes, scored)
            except KeyboardInterrupt:
                state.episodes, state.best, state.solved, state.finished = before
                raise
            state.elapsed = elapsed_before + time.perf_counter() - started
            row["elapsed_s"] = round(state.elapsed, 3)
            state.log.append(row)
            state.learner = learner.to_json()
            if state.solved is None and state.episodes >= state.budget:
                state.finished = "budget"
            _save(handle)
            if report is not None:
                report(state, row)
            return bool(state.finished)

        try:
            learner.run(state, end_round)
        except KeyboardInterrupt:
            state.stopped = True
            _save(handle)
            raise
        if not state.finished:  # the learner ran out of budget inside a round
            state.finished = "budget"
    state.stopped = False
    _save(handle)  # training is over: a Ctrl-C in the validation resumes into it (PPO's learner could not resume)
    _validate_best(handle)
    _save(handle)
    finish(handle)
    return state


def _close_round(handle: Handle, stopping: StoppingRule, state: BaselineState, episodes: int,
                 scored: Sequence[Scored]) -> dict[str, Any]:
    config = handle.config
    rank = config.selection.rank
    state.episodes += episodes
    mazes = generation_seeds(config, state.round) if config.family is not None else None
    entries = [entry(config, table, evaluation, state.round, mazes) for table, evaluation in scored]
    order = best_first([entry_rank_key(e, rank) for e in entries])
    if entries and (state.best is None or entry_rank_key(entries[order[0]], rank) > entry_rank_key(state.best, rank)):
        state.best = entries[order[0]]
    if config.evolution.stop_on_success:
        screened = StoppingRule.screened(state)  # type: ignore[arg-type]
        for i in order:
            table, evaluation = scored[i]
            key = ("table", table)
            if not evaluation.reached_goal or key in screened:
                continue
            screened.add(key)
            block = stopping.screen(state, key, state.round)  # type: ignore[arg-type]
            if block is not None:
                state.solved = {**entries[i], "validation": block, "episodes": state.episodes}
                state.best = dict(state.solved)
                state.best.pop("episodes")
                state.finished = "solved"
                break
    fitnesses = [e.fitness for _, e in scored] or [float("nan")]
    sizes = [e["size"] for e in entries] or [0]
    row = {"generation": state.round, "evaluations": episodes, "cache_hits": 0,
           "best": state.best["evaluation"]["fitness"] if state.best else fitnesses[0],
           "mean": statistics.fmean(fitnesses), "median": statistics.median(fitnesses),
           "reached_goal": sum(e.reached_goal for _, e in scored), "mean_size": statistics.fmean(sizes),
           "max_size": max(sizes), "elapsed_s": 0.0}
    state.round += 1
    return row


def _validate_best(handle: Handle) -> None:
    """The best program's validation block, as evolution gives its records one (a verdict of
    the stopping rule with a full block is reused)."""
    best, settings = handle.state.best, handle.config.evolution.validation
    if best is None or best.get("validation") is not None:
        return
    key = behaviour_key(from_tokens(best["program"], make_pset("strict"), 17, "best"), "strict")
    for verdict in handle.state.validated:
        if verdict["key"] == key_json(key) and verdict["validation"] is not None:  # type: ignore[arg-type]
            best["validation"] = verdict["validation"]
            return
    result = validate(validation_experiments(handle.experiment), key, settings.trials, seed=DEFAULT_VALIDATION_SEED)
    best["validation"] = result.to_json(settings.min_rate, min_mazes(handle.config))


def _save(handle: Handle) -> None:
    state, folder = handle.state, handle.folder
    checkpoint.save(folder.checkpoint, state)
    folder.write_log(state.log)
    if state.best is not None:
        record = folder.record(state.best, handle.config, handle.experiment.maze)
        record["method"] = state.method
        record["episodes"] = state.episodes
        write_json(folder.path / "best.json", record)


def finish(handle: Handle) -> None:
    """The best program's first scoring episode drawn, as evolution draws its best."""
    best = handle.state.best
    if best is None:
        return
    seed = best["evaluation"]["trials"][0]["seed"]
    tree = from_tokens(best["program"], make_pset("strict"), 17, "best")
    experiment = entry_experiment(handle.config, best) if handle.config.family is not None else handle.experiment
    result = experiment.run(controller_for(behaviour_key(tree, "strict")), seed)
    path_plot(experiment.maze, result, handle.folder.path / "best-path.png")


def check_extra(method: str) -> None:
    """A one-line error naming the extra to install, before any folder is made."""
    import importlib.util

    needs = {"random": [], "qlearning": [("gymnasium", "gym")], "ppo": [("gymnasium", "rl"),
                                                                      ("stable_baselines3", "rl"), ("torch", "rl")]}
    for module, extra in needs.get(method, []):
        if importlib.util.find_spec(module) is None:
            raise DogbotError(f"dogbot baseline {method} needs {module} (not installed): pip install 'dogbot[{extra}]'")

