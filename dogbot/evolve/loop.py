"""The paper's search (section 4): evaluate, keep the best, breed, repeat.

Each generation: every program is scored on ``trials`` noisy episodes whose
seeds depend only on (run seed, generation, trial), so all programs of a
generation face the same noise, and a program that comes back is re-tested on
new seeds (with ``evolution.memory``, and ranked on all its trials so far:
dogbot.evolve.memory). The next generation is the offspring alone: an elite
program comes back through reproduction's copies, each drawn from the elite at
random, so with few offspring one may miss a generation (about
``offspring x p_reproduction / elite`` copies each: 5 for the paper's 500 and 10).
The ``parents`` best are kept (truncation); ``offspring`` new programs are
bred from them with the four operators. A program that reaches the goal in all
its trials is a candidate; with ``stop_on_success`` the run ends when a
candidate (after ``confirm_trials`` episodes on fresh seeds, when asked) also
passes ``evolution.validation`` (dogbot.evolve.robustness).

With a maze family, each generation is evaluated in mazes of its own, drawn
for it alone (dogbot.evolve.family), and validation runs in the test mazes.
With ``selection.method: random`` nothing is bred: every generation after the
first is ``gp.offspring`` fresh random programs, the same evaluation budget as
GP's, and the run keeps the best it has seen (random search, the yardstick).

All breeding randomness comes from one ``random.Random`` seeded by the run seed
and saved in every checkpoint, so a resumed run continues exactly.
"""

from __future__ import annotations

import random
import statistics
import time
from collections import Counter
from collections.abc import Callable
from typing import Any

from deap import gp

from dogbot.evolve.backends import Evaluator
from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.family import GenerationDraws, min_mazes, validation_experiments
from dogbot.evolve.memory import Record, remembered
from dogbot.evolve.logrow import LogRow
from dogbot.evolve.novelty import NoveltyArchive, novelty_order
from dogbot.evolve.racing import evaluate_generation
from dogbot.evolve.robustness import StoppingRule, key_json
from dogbot.evolve.scoring import Evaluation, evaluate_key
from dogbot.evolve.selection import best_distinct, best_first, entry_rank_key, parent_order, rank_key
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import BehaviourKey, behaviour_key
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset
from dogbot.gp.text import to_text
from dogbot.gp.tokens import from_tokens, to_tokens
from dogbot.gp.variation import breed
from dogbot.programfile import load_seed_programs

HALL_OF_FAME_SIZE = 10
CONFIRM_CANDIDATES = 10  # new candidates re-tested (confirmed or validated) per generation, at most

GenerationCallback = Callable[[RunState, dict[str, Any]], None]


class Evolution:
    """One run: create or resume a RunState and advance it generation by generation."""

    def __init__(self, experiment: Experiment, evaluator: Evaluator, source: str = "checkpoint"):
        self.source = source  # where populations come from, for error messages
        self.experiment = experiment
        self.config = experiment.config
        self.evaluator = evaluator
        self.pset = make_pset(self.config.gp.typing)
        self._stopping: StoppingRule | None = None
        self._validation: list[Experiment] | None = None
        self._draws = GenerationDraws(experiment)
        # Trees and keys carried from one generation to the next (see _parsed).
        self._known: dict[tuple[str, ...], tuple[gp.PrimitiveTree, BehaviourKey]] = {}
        self._bred: dict[tuple[str, ...], gp.PrimitiveTree] = {}

    @property
    def validation_experiments(self) -> list[Experiment]:
        """Where validation runs: every maze of the run, each on its own; for a maze
        family, its first ``evolution.validation.mazes`` test mazes (drawn once, when needed)."""
        if self._validation is None:
            self._validation = validation_experiments(self.experiment)
        return self._validation

    @property
    def stopping(self) -> StoppingRule:
        if self._stopping is None:
            self._stopping = StoppingRule(self.validation_experiments, self.config.evolution.validation, self.min_mazes)
        return self._stopping

    @property
    def min_mazes(self) -> float | None:
        """A maze family's share of test mazes to pass (None: every maze, as for files)."""
        return min_mazes(self.config)

    def generation_experiment(self, generation: int) -> Experiment:
        """The experiment generation ``generation`` is evaluated in (a family's draw)."""
        return self._draws(generation)

    def key_of(self, tokens: list[str]) -> tuple[str, tuple[str, ...]]:
        return behaviour_key(self.tree(tokens), self.config.gp.typing)

    # -- trees <-> tokens --------------------------------------------------
    def tree(self, tokens: list[str], key: str = "program") -> gp.PrimitiveTree:
        return from_tokens(tokens, self.pset, self.config.gp.max_depth, self.source, key=key)

    def initial_state(self) -> RunState:
        gp_config = self.config.gp
        rng = random.Random(self.config.seed)
        seeded: list[gp.PrimitiveTree] = []
        for spec in self.config.init.seed_from:
            seeded.extend(load_seed_programs(spec, gp_config.typing, gp_config.max_depth))
        if len(seeded) > gp_config.population:
            seeded = seeded[: gp_config.population]
        low, high = gp_config.init_depth
        fresh = random_population(self.pset, gp_config.population - len(seeded), low, high, rng)
        population = [to_tokens(t) for t in seeded + list(fresh)]
        return RunState(generation=0, population=population, rng_state=RunState.rng_to_json(rng))

    def _parsed(self, population: list[list[str]]) -> tuple[list[gp.PrimitiveTree], list[BehaviourKey]]:
        """Each program's tree and behaviour key. About half of a bred population
        repeats another program (reproduction's copies, operators that give a
        parent back unchanged), and the elite comes back every generation, so
        equal token lists share one tree and one key, and a program this object
        keyed last generation or bred is not parsed again. All of it is safe
        because a tree is never changed once made, and equal token lists give
        equal trees and keys wherever they came from."""
        known, bred = self._known, self._bred
        parsed: dict[tuple[str, ...], tuple[gp.PrimitiveTree, BehaviourKey]] = {}
        for i, tokens in enumerate(population):
            program = tuple(tokens)
            if program in parsed:
                continue
            if program in known:
                parsed[program] = known[program]
                continue
            tree = bred.get(program)
            if tree is None:  # a program from a file or a checkpoint: parsed with every check
                tree = self.tree(tokens, f"population[{i}]")
            parsed[program] = tree, behaviour_key(tree, self.config.gp.typing)
        self._known, self._bred = parsed, {}
        pairs = [parsed[tuple(tokens)] for tokens in population]
        return [tree for tree, _ in pairs], [key for _, key in pairs]

    # -- one generation ----------------------------------------------------
    def step(self, state: RunState) -> dict[str, Any]:
        """Evaluate ``state``'s population, log it, and breed the next one (in place).
        Returns the log row."""
        started = time.perf_counter()
        config = self.config
        g = state.generation
        trees, keys = self._parsed(state.population)
        copies = Counter(keys)
        distinct = list(copies)
        priors = remembered(state, distinct) if config.evolution.memory else None
        by_key = evaluate_generation(self.evaluator, self.generation_experiment(g), distinct, copies, g, priors)
        evaluations = [by_key[k] for k in keys]
        rank = config.selection.rank
        records: list[Record | None] = [None] * len(keys)
        if priors is not None:
            pooled = {k: priors[k] + Record.of(by_key[k]) for k in distinct}
            state.memory = [{"key": key_json(k), **pooled[k].to_json()} for k in distinct]  # type: ignore[arg-type]
            records = [pooled[k] for k in keys]
        scores = [rank_key(e, rank) if r is None else r.rank_key(rank) for e, r in zip(evaluations, records)]
        # Best first; ties keep population order, so the ranking is deterministic.
        order = best_first(scores)

        self._update_hall_of_fame(state, trees, keys, evaluations, records, scores, g)
        best_i = order[0]
        if state.best is None or scores[best_i] > entry_rank_key(state.best, rank):
            state.best = self._entry(trees[best_i], evaluations[best_i], g, records[best_i])

        solved = self._find_solution(state, trees, keys, evaluations, records, order, g) if config.evolution.stop_on_success else None
        fitnesses = [e.fitness for e in evaluations]
        sizes = [len(t) for t in trees]
        row = {
            "generation": g,
            "evaluations": sum(len(by_key[k].trials) for k in distinct),
            "cache_hits": sum(len(e.trials) for e in evaluations) - sum(len(by_key[k].trials) for k in distinct),
            "best": max(fitnesses),
            "mean": statistics.fmean(fitnesses),
            "median": statistics.median(fitnesses),
            "reached_goal": sum(e.reached_goal for e in evaluations),
            "mean_size": statistics.fmean(sizes),
            "max_size": max(sizes),
        }
        parents = order
        if config.selection.method == "novelty":
            archive = NoveltyArchive.from_json(state.novelty, config.selection.archive_threshold)
            behaviours = [_final_position(e) for e in evaluations]
            parents, novelty = novelty_order(behaviours, [e.fitness for e in evaluations], archive, config.selection)
            state.novelty = archive.to_json()
            row["mean_novelty"] = float(novelty.mean())
            row["archive"] = len(archive.points)
        if solved is not None:
            state.solved = solved
            state.best = solved
            state.finished = "solved"
        elif g >= config.evolution.generations:
            state.finished = "generations"
        elif config.selection.method == "random":
            rng = state.rng()
            low, high = config.gp.init_depth
            fresh = random_population(self.pset, config.gp.offspring, low, high, rng)
            self._next(state, fresh, rng)
        else:
            rng = state.rng()
            chosen = parent_order(evaluations, parents, config.selection.method, config.gp.parents, config.gp.elite, rng)
            kept = [trees[i] for i in chosen]
            probs = config.gp.probabilities.model_dump()
            offspring = breed(
                kept, config.gp.offspring, config.gp.elite, probs, self.pset,
                config.gp.max_depth, tuple(config.gp.mutation_depth), rng,
            )
            self._next(state, offspring, rng)
        state.elapsed += time.perf_counter() - started
        row["elapsed_s"] = round(state.elapsed, 3)
        row = LogRow.model_validate(row).to_json()
        state.log.append(row)
        return row

    def _next(self, state: RunState, programs: list[gp.PrimitiveTree], rng: random.Random) -> None:
        """Make ``programs`` the population of the next generation."""
        state.population = [to_tokens(t) for t in programs]
        self._bred = {tuple(tokens): tree for tokens, tree in zip(state.population, programs)}
        state.rng_state = RunState.rng_to_json(rng)
        state.generation += 1

    def _entry(self, tree: gp.PrimitiveTree, evaluation: Evaluation, generation: int,
               record: Record | None = None) -> dict[str, Any]:
        entry: dict[str, Any] = {
            "program": to_tokens(tree),
            "text": to_text(tree),
            "size": len(tree),
            "generation": generation,
            "evaluation": evaluation.to_json(),
        }
        if record is not None:
            entry["record"] = record.to_json()
        family = self.generation_experiment(generation).config.family
        if family is not None:
            entry["mazes"] = list(family.drawn)  # the trials' mazes: its generation's draw
        return entry

    def _update_hall_of_fame(self, state, trees, keys, evaluations, records, scores, g) -> None:  # type: ignore[no-untyped-def]
        """The best distinct behaviours ever seen, each by its smallest program."""
        rank = self.config.selection.rank
        entries = {tuple(e["key"]): e for e in state.hall_of_fame}
        for i in best_distinct(keys, [len(t) for t in trees], scores, HALL_OF_FAME_SIZE):
            key = key_json(keys[i])
            entry = self._entry(trees[i], evaluations[i], g, records[i])
            entry["key"] = key
            old = entries.get(tuple(key))
            new_rank = entry_rank_key(entry, rank)
            if old is None or new_rank > entry_rank_key(old, rank) or (
                new_rank == entry_rank_key(old, rank) and entry["size"] < old["size"]
            ):
                entries[tuple(key)] = entry
        ordered = sorted(
            entries.values(), key=lambda e: (tuple(-v for v in entry_rank_key(e, rank)), e["size"], e["generation"])
        )
        state.hall_of_fame = ordered[:HALL_OF_FAME_SIZE]

    def _find_solution(self, state, trees, keys, evaluations, records, order, g):  # type: ignore[no-untyped-def]
        """The best candidate that passes validation, if any, with its validation block."""
        confirm = self.config.evolution.confirm_trials
        checked: set[Any] = set()
        screened = self.stopping.screened(state)  # in earlier generations, and failed (a pass ends the run)
        tried = 0
        for i in order:
            if not evaluations[i].reached_goal or keys[i] in checked or keys[i] in screened:
                continue
            checked.add(keys[i])
            if tried >= CONFIRM_CANDIDATES:
                break
            tried += 1
            entry = self._entry(trees[i], evaluations[i], g, records[i])
            if confirm:
                seeds = [episode_seed(self.config.seed, g, k, stream=1) for k in range(confirm)]
                confirmation = evaluate_key(self.generation_experiment(g), keys[i], seeds)
                entry["confirmation"] = {"trials": confirm, "reached_goal": sum(t.terms["isGoal"] for t in confirmation.trials)}
                if not confirmation.reached_goal:
                    continue
            block = self.stopping.screen(state, keys[i], g, entry if self.config.evolution.finalists else None)
            if block is not None:
                entry["validation"] = block
                return entry
        return None


def _final_position(evaluation: Evaluation) -> tuple[float, ...]:
    """The behaviour novelty search compares: the mean final position over the trials,
    maze by maze (x1, y1, x2, y2, ... with several mazes)."""
    behaviour: list[float] = []
    for maze in sorted({t.maze for t in evaluation.trials}):
        trials = [t for t in evaluation.trials if t.maze == maze]
        behaviour += [statistics.fmean(t.final[0] for t in trials), statistics.fmean(t.final[1] for t in trials)]
    return tuple(behaviour)


