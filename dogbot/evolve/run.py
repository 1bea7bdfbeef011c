"""Start or resume a run in its folder, advance it to the end, write its outputs."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

import pydantic

from dogbot.config import EvolutionConfig, ExperimentConfig, load_config
from dogbot.episode.fitness import FitnessFunction
from dogbot.errors import ConfigError, UsageError
from dogbot.evolve.backends import make_evaluator
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.family import check_test_mazes, entry_experiment, run_experiment
from dogbot.evolve.loop import Evolution
from dogbot.evolve.pool import LocalPool, default_workers
from dogbot.evolve.robustness import best_by_validation, finalists, validate_records
from dogbot.evolve.validation import Progress
from dogbot.evolve.runfolder import RunFolder
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.primitives import make_pset
from dogbot.gp.tokens import from_tokens
from dogbot.programfile import split_spec
from dogbot.resources import installed, resolve_config, shipped
from dogbot.validation import config_error_from
from dogbot.viz.run import fitness_plot, path_plot

Reporter = Callable[[RunState, dict[str, Any]], None]


@dataclass
class RunHandle:
    """What a caller needs while a run goes: its folder, config and state."""

    folder: RunFolder
    config: ExperimentConfig
    experiment: Experiment
    state: RunState
    new: bool = False  # this call laid out the folder (a failed start removes it again)
    validation_s: float = 0.0  # wall time of the records' validation at the end of ``advance`` (0: none ran)


def default_out(config: ExperimentConfig, root: Path = Path("runs")) -> Path:
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    return root / f"{config.name}-{config.seed}-{stamp}"


def prepare(
    config_file: str | Path | None,
    *,
    out: str | Path | None = None,
    seed: int | None = None,
    generations: int | None = None,
    resume: str | Path | None = None,
    overrides: dict[str, Any] | None = None,
    fitness: FitnessFunction | None = None,
) -> RunHandle:
    """A new run from a config file (a path or a shipped name), or the stopped run in ``resume``.

    ``fitness`` scores each episode instead of the config's paper fitness (a
    module-level function when the run has several workers, which import it). The
    run folder records its name (never the code): a resume must pass the same ``fitness``."""
    if resume is not None:
        folder = RunFolder(Path(resume))
        _check_resumed_fitness(folder, fitness)
        handle = _reopen(folder, generations)
        handle.experiment.score = fitness
        return handle
    assert config_file is not None
    config_file = resolve_config(config_file)  # a path, or a shipped config's name
    flags = {key: value for key, value in (("seed", seed), ("evolution.generations", generations)) if value is not None}
    config = load_config(config_file, overrides, flags)
    _check_seed_sources(config, config_file)
    _check_new_run(config, config_file, set(overrides or ()))
    check_test_mazes(config, config_file, set(overrides or ()))
    experiment = run_experiment(config, str(config_file))
    # Everything that can fail on bad input happens before the folder exists.
    state = Evolution(experiment, LocalPool(experiment, 1)).initial_state()
    folder = RunFolder(Path(out) if out is not None else default_out(config))
    folder.check_new()  # outside the clean-up below: an existing run is never discarded
    try:
        stored = folder.create(config, experiment.mazes)
        if fitness is not None:
            folder.write_fitness_name(fitness_name(fitness))
        folder.save(state, stored, experiment.maze)
    except BaseException:
        folder.discard()  # disk full half way, say: no half-made folder
        raise
    if config.family is None:  # a family's experiment keeps its draw, which the stored config leaves out
        here = stored.with_mazes([m.source for m in experiment.mazes])
        experiment = Experiment(here, experiment.maze, experiment.others, score=fitness)
    else:
        experiment.score = fitness
    return RunHandle(folder, stored, experiment, state, new=True)


def _check_new_run(config: ExperimentConfig, source: Path, given: set[str]) -> None:
    """Settings a new evolution run cannot work with (a baseline shares the schema, not these);
    ``given``: the keys set with --set, which is blamed for them."""
    def blame(*keys: str) -> str | Path:
        return "--set" if given & set(keys) else source

    gp = config.gp
    if config.selection.method != "random":  # random search breeds nothing
        for key in ("population", "offspring"):  # the kept programs: the population at first, then the offspring
            if gp.elite > getattr(gp, key):
                raise ConfigError(f"{gp.elite} exceeds gp.{key} ({getattr(gp, key)}): the elite is drawn from those kept",
                                  source=blame("gp.elite", f"gp.{key}"), key="gp.elite")
    if not config.evaluation.cache:
        raise ConfigError("false is not offered: identical programs share their episodes, with the same results as "
                          "evaluating each copy (log.csv's cache_hits counts the episodes saved)",
                          source=blame("evaluation.cache"), key="evaluation.cache")


def fitness_name(fitness: FitnessFunction) -> str:
    """How a run folder names a custom fitness: module.qualname."""
    module = getattr(fitness, "__module__", None) or "?"
    return f"{module}.{getattr(fitness, '__qualname__', type(fitness).__qualname__)}"


def _check_resumed_fitness(folder: RunFolder, fitness: FitnessFunction | None) -> None:
    """A run goes on with the fitness it began with: a resume that would silently swap it
    (the CLI, which knows only the config's) is refused in one line."""
    if not folder.checkpoint.exists() and not folder.config_file.exists():
        return  # not a run folder: _reopen says so
    recorded, given = folder.fitness_name(), None if fitness is None else fitness_name(fitness)
    if recorded == given:
        return
    if recorded is None:
        what = f"this run was started with the config's fitness; resume it without fitness= (got {given})"
    elif given is None:
        what = (f"this run was started with the custom fitness {recorded}; resume it from Python with "
                f"prepare(resume=..., fitness={recorded.rsplit('.', 1)[-1]})")
    else:
        what = f"this run was started with the custom fitness {recorded}, not {given}"
    raise ConfigError(what, source=folder.path, key="fitness")


def _check_seed_sources(config: ExperimentConfig, config_file: str | Path) -> None:
    """A seed_from file that does not exist yet is the output of a run still to be made: say which key and what to do."""
    for i, spec in enumerate(config.init.seed_from):
        path, _ = split_spec(spec)
        if path.exists():
            continue
        if installed(path):  # a shipped config of a wheel: its runs would go into site-packages
            root = shipped("configs").parent.resolve()  # what dogbot init copies, laid out the same
            run, config = path.parent.relative_to(root), Path(config_file).resolve().relative_to(root)
            what = (f"a shipped config cannot use runs inside the installed package; copy the examples with "
                    f"dogbot init DIR, then in DIR run: dogbot evolve CONFIG --out {run}, then dogbot evolve {config}")
        else:
            what = f"run that first (dogbot evolve CONFIG --out {path.parent})"
        raise ConfigError(f"{path} does not exist: it is written by an earlier run; {what}",
                          source=config_file, key=f"init.seed_from[{i}]")


def _reopen(folder: RunFolder, generations: int | None) -> RunHandle:
    """The run in ``folder``, wherever it was stopped: before its first checkpoint
    (start it from its config), mid-way (its checkpoint), or after its last
    checkpoint but before all outputs were written (``advance`` rebuilds them)."""
    config = load_config(folder.config_file)
    source = str(folder.config_file)
    limit = config.evolution.generations  # the stored one
    if generations is not None:
        try:  # validated like a config value: the same bounds apply
            evolution = EvolutionConfig.model_validate({**config.evolution.model_dump(), "generations": generations})
        except pydantic.ValidationError as error:
            raise config_error_from(error, "--generations") from None
        config = config.model_copy(update={"evolution": evolution})
    experiment = run_experiment(config, source)
    if folder.checkpoint.exists():
        state = folder.load_state()  # validated: one-line errors for a damaged file
        _check_contents(state, config, folder.checkpoint)
        if generations is not None and state.finished == "generations" and state.generation < generations:
            raise UsageError(f"this run ended at its generation limit; it cannot be extended to {generations}",
                             source="--generations")
        if generations is not None and state.finished and generations != limit:
            # Its stored limit is the budget the report judges it by: a finished run keeps it.
            raise UsageError(f"this run is finished ({state.finished}) with a limit of {limit} generations; "
                             f"a limit of {generations} would misstate its budget", source="--generations")
        if generations is not None and not state.finished and generations < state.generation:
            # Generation state.generation is bred already; a lower limit would still evaluate it.
            raise UsageError(f"this run has evaluated generations 0-{state.generation - 1} and bred generation "
                             f"{state.generation}; give {state.generation} or more", source="--generations")
    else:
        outputs = [name for name in ("best.json", "hall_of_fame.json") if (folder.path / name).exists()]
        log = folder.path / "log.csv"
        if log.is_file() and len(log.read_bytes().splitlines()) > 1:  # rows, not just the header
            outputs.append(log.name)
        if outputs:  # a run's results without its state: starting again would write over them
            raise ConfigError(f"holds {', '.join(outputs)} but no checkpoint.json, so it cannot be resumed; "
                              "restore the checkpoint, or start the run in another folder", source=folder.path)
        state = Evolution(experiment, LocalPool(experiment, 1)).initial_state()
    if generations is not None:
        folder.write_config(config)  # stored, so that a later resume without the option keeps the new limit
    return RunHandle(folder, config, experiment, state)


def _check_contents(state: RunState, config: ExperimentConfig, source: Path) -> None:
    """What the checkpoint's schema cannot know: every program parses for the run's typing,
    and the novelty archive's points have the run's behaviour length (x, y per maze), so a
    damaged file is one line now, not a traceback a generation later."""
    if state.finished == "solved" and state.solved is None:
        raise ConfigError("the run is finished as solved but holds no solved entry", source=source, key="solved")
    pset = make_pset(config.gp.typing)
    records, screened = _entries(state)
    programs = [(f"population[{i}]", tokens) for i, tokens in enumerate(state.population)]
    programs += [(f"{name}.program", entry["program"]) for name, entry in records + screened]
    for key, tokens in programs:
        from_tokens(tokens, pset, config.gp.max_depth, source, key=key)
    _check_entries(records, screened, state, config, source)
    length = 2 * config.mazes_per_evaluation
    for i, point in enumerate((state.novelty or {}).get("points", [])):
        if len(point) != length:
            raise ConfigError(f"{len(point)} numbers, but this run's behaviours have {length} (x, y per maze)",
                              source=source, key=f"novelty.points[{i}]")


def _entries(state: RunState) -> tuple[list[tuple[str, dict[str, Any]]], list[tuple[str, dict[str, Any]]]]:
    """The checkpoint's program entries with their key paths: the records (best, solved, hall of
    fame, finalists), which carry validation blocks, and the screened candidates' entries, which do not."""
    records = [(name, entry) for name, entry in (("best", state.best), ("solved", state.solved)) if entry is not None]
    records += [(f"{name}[{i}]", entry) for name, kept in (("hall_of_fame", state.hall_of_fame),
                                                           ("finalists", state.finalists)) for i, entry in enumerate(kept)]
    screened = [(f"validated[{i}].entry", v["entry"]) for i, v in enumerate(state.validated) if v.get("entry") is not None]
    return records, screened


def _check_entries(records: list[tuple[str, dict[str, Any]]], screened: list[tuple[str, dict[str, Any]]],
                   state: RunState, config: ExperimentConfig, source: Path) -> None:
    """Each entry as the run made it: a maze family's entries name the ``per_generation`` mazes
    their trials ran in (best.json is rebuilt from them), and every validation block ran the
    run's validation (``best_by: validation`` ranks blocks on their mazes passed, so a block of
    fewer mazes would be compared as an equal)."""
    blocks = [(f"{name}.validation", entry.get("validation")) for name, entry in records]
    blocks += [(f"validated[{i}].validation", v["validation"]) for i, v in enumerate(state.validated)]
    settings = config.evolution.validation
    mazes = settings.mazes if config.family is not None else config.mazes_per_evaluation
    for key, block in blocks:
        if block is not None and (len(block["mazes"]) != mazes or block["trials"] != mazes * settings.trials):
            raise ConfigError(f"{len(block['mazes'])} mazes and {block['trials']} episodes, but this run validates "
                              f"in {mazes} mazes, {settings.trials} episodes each", source=source, key=key)
    if config.family is None:
        return
    for key, entry in records + screened:
        seeds = entry.get("mazes")  # a list, if given: the schema checks that
        if seeds is None or len(seeds) != config.family.per_generation:
            got = "none" if seeds is None else len(seeds)
            raise ConfigError(f"the seeds of the mazes its trials ran in: {got}, but this run's generations draw "
                              f"{config.family.per_generation}", source=source, key=f"{key}.mazes")


def advance(
    handle: RunHandle, workers: int | None = None, report: Reporter | None = None, scheduler: str | None = None,
    validating: Progress | None = None,
) -> RunState:
    """Run generations until the run finishes; checkpoint after each one; then validate its records.
    Interrupting (Ctrl-C) loses at most the generation in progress.
    ``scheduler`` sends the evaluations to that Dask cluster (results are the same).
    ``validating`` is told the validation's progress, and ``handle.validation_s`` its wall time."""
    experiment = handle.experiment
    with make_evaluator(experiment, workers or handle.config.evaluation.workers, address=scheduler) as evaluator:
        evolution = Evolution(experiment, evaluator, source=str(handle.folder.checkpoint))
        state = handle.state
        # Every output derives from the checkpoint; rewriting them repairs a run
        # stopped between its final checkpoint and its last files.
        handle.folder.save(state, handle.config, experiment.maze)
        while not state.finished:
            try:
                row = evolution.step(state)
            except BaseException:
                # step changes the state in place as it goes (memory, hall of fame, best, then
                # screening): a caller that goes on after a Ctrl-C (the Python API) must go on
                # from the last checkpoint, not from half a generation, which the next call saves.
                handle.state = handle.folder.load_state()
                raise
            handle.folder.save(state, handle.config, experiment.maze)
            if report is not None:
                report(state, row)
        # Every record carries its validation; a resume after this point has nothing to redo.
        if handle.config.evolution.finalists and state.solved is None and not state.finalists:
            state.finalists = finalists(state, handle.config.evolution.finalists)
        local = workers or handle.config.evaluation.workers or default_workers()
        started = time.perf_counter()
        changed = validate_records(state, evolution.validation_experiments, handle.config.evolution.validation,
                                   evolution.key_of, local, validating, evolution.min_mazes)
        if changed:
            handle.validation_s = time.perf_counter() - started
        if handle.config.evolution.best_by == "validation":
            changed = best_by_validation(state) or changed
        if changed:
            handle.folder.save(state, handle.config, experiment.maze)
    finish(handle)
    return state


def finish(handle: RunHandle) -> None:
    """Pictures for the finished run: fitness curve and the best program's path."""
    state, experiment = handle.state, handle.experiment
    fitness_plot(state.log, handle.folder.path / "fitness.png", title=f"{handle.config.name} (seed {handle.config.seed})")
    if state.best is not None:
        evolution = Evolution(experiment, LocalPool(experiment, 1), source=str(handle.folder.checkpoint))
        tree = evolution.tree(state.best["program"], key="best.program")
        seed = state.best["evaluation"]["trials"][0]["seed"]
        if handle.config.family is not None:
            experiment = entry_experiment(handle.config, state.best)
        result = experiment.run(controller_for(behaviour_key(tree, handle.config.gp.typing)), seed)
        path_plot(experiment.maze, result, handle.folder.path / "best-path.png")
