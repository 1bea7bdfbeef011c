"""A generation's trials: every program gets ``trials``; those that reached the goal get
up to ``goal_trials``, raced.

Most programs never reach the goal, and for them a few trials rank them well
enough; what needs many trials is telling a robust program from a lucky one.
So only programs that reached the goal in a first trial get the extra ones.

Racing (``evolution.race``): the extra trials are run one at a time, and after
each a program stops getting more once it can no longer enter the kept
parents whatever its remaining trials give, because at least ``parents``
programs (counting duplicates in the population) are already surely ranked
above it. "Surely" uses bounds: a program's final success rate lies between
its successes so far and that plus its remaining trials, over ``goal_trials``;
its final mean fitness between the worst and the best an episode can score.
The decisions depend only on episode results, which depend only on the seeds,
so racing is the same for any number of workers and after a resume. A stopped
program is ranked on the trials it ran: its success rate and mean over them
are at most its upper bounds, so it still ranks below the parents.

With ``evolution.memory`` the bounds are those of the pooled record
(dogbot.evolve.memory): the trials of earlier generations count, and the rate
is the posterior mean the ranking uses.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, replace

from dogbot.config import ExperimentConfig
from dogbot.evolve.backends import Evaluator
from dogbot.evolve.memory import Record
from dogbot.evolve.scoring import Evaluation
from dogbot.experiment import Experiment, episode_seed


def merged(first: Evaluation, more: Evaluation) -> Evaluation:
    trials = first.trials + more.trials
    return Evaluation(fitness=math.fsum(t.fitness for t in trials) / len(trials), trials=tuple(trials))


def episode_bounds(experiment: Experiment) -> tuple[float, float]:
    """The lowest and highest fitness one episode can score, each term at its extremes.
    ``minDistance`` is at most the start's distance to the goal (the minimum includes it).
    A custom fitness (``experiment.score``) has no known bounds: unbounded, so racing on
    fitness cuts no program before its trials are done."""
    if experiment.score is not None:
        return -math.inf, math.inf
    w = experiment.config.fitness.weights()
    farthest = max(_start_distance(experiment, m) for m in range(len(experiment.mazes)))
    spans = [
        (0.0, w.goal),
        (0.0, -w.distance * farthest),
        (-abs(w.obstacle), abs(w.obstacle)),
        (0.0, -w.killed),
        (0.0, -w.time * experiment.config.episode.max_steps),
    ]
    low = w.base + sum(min(a, b) for a, b in spans)
    high = w.base + sum(max(a, b) for a, b in spans)
    return low, high


def _start_distance(experiment: Experiment, maze: int) -> float:
    """The goal's distance from the start, in the config's metric (every episode resets the body)."""
    body = experiment.body_for(maze)
    body.reset(0)
    return body.distance_to_goal()


@dataclass
class _Race:
    """One program's trials so far, and where its final success rate and mean can still go."""

    evaluation: Evaluation
    copies: int  # programs in the population with this behaviour
    planned: int  # seeds it would get in all
    per_seed: int  # trials per seed: one per maze
    prior: Record | None = None  # with memory: the record of earlier generations

    def _counts(self) -> tuple[int, int]:
        """(trials in all, trials still to come)."""
        total = self.planned * self.per_seed
        return total, total - len(self.evaluation.trials)

    def rate_bounds(self) -> tuple[float, float]:
        total, left = self._counts()
        successes = sum(bool(t.terms["isGoal"]) for t in self.evaluation.trials)
        if self.prior is None:
            return successes / total, (successes + left) / total
        # The pooled record's own rate (the one ranking uses), at none and at all of ``left``.
        sure = Record(self.prior.trials + total, self.prior.goals + successes)
        return sure.rate, replace(sure, goals=sure.goals + left).rate

    def fitness_bounds(self, low: float, high: float) -> tuple[float, float]:
        total, left = self._counts()
        done = math.fsum(t.fitness for t in self.evaluation.trials)
        if self.prior is not None:
            done, total = self.prior.fitness_sum + done, self.prior.trials + total
        if not left:  # (0 x an infinite bound would be NaN)
            return done / total, done / total
        return (done + left * low) / total, (done + left * high) / total


def _kth_best_lower(values: Sequence[tuple[float, int]], k: int) -> float:
    """The k-th largest lower bound, counting each program as often as it occurs."""
    seen = 0
    for value, copies in sorted(values, key=lambda v: -v[0]):
        seen += copies
        if seen >= k:
            return value
    return -math.inf


def _still_in(
    races: dict[Hashable, _Race], racing: list[Hashable], parents: int, rank: str, bounds: tuple[float, float]
) -> list[Hashable]:
    """The programs of ``racing`` whose best possible final rank could still reach the
    ``parents``-th best sure one (ties go on: they are decided by mean fitness later)."""
    if rank == "success":
        lower = [(r.rate_bounds()[0], r.copies) for r in races.values()]
        cut = _kth_best_lower(lower, parents)
        return [k for k in racing if races[k].rate_bounds()[1] >= cut]
    lower = [(r.fitness_bounds(*bounds)[0], r.copies) for r in races.values()]
    cut = _kth_best_lower(lower, parents)
    return [k for k in racing if races[k].fitness_bounds(*bounds)[1] >= cut]


def evaluate_generation(
    evaluator: Evaluator,
    experiment: Experiment,
    keys: Sequence[Hashable],
    copies: dict[Hashable, int],
    generation: int,
    priors: dict[Hashable, Record] | None = None,
) -> dict[Hashable, Evaluation]:
    """The evaluation of every distinct behaviour in ``keys`` for ``generation``.
    ``copies`` counts each behaviour's programs in the population (racing ranks programs).
    ``priors``: with memory, every key's record of earlier generations (empty for new keys)."""
    config: ExperimentConfig = experiment.config
    ev = config.evolution
    seeds = [episode_seed(config.seed, generation, t) for t in range(ev.most_trials)]
    results = dict(zip(keys, evaluator.evaluate(list(keys), seeds[: ev.trials], experiment)))
    extended = [k for k in keys if any(t.terms["isGoal"] for t in results[k].trials)]
    if ev.most_trials == ev.trials or not extended:
        return results
    per_seed = len(experiment.mazes)
    goal = set(extended)
    races = {
        k: _Race(results[k], copies[k], ev.most_trials if k in goal else ev.trials, per_seed,
                 None if priors is None else priors.get(k, Record()))
        for k in keys
    }
    bounds = episode_bounds(experiment)
    for t in range(ev.trials, ev.most_trials):
        if ev.race:
            extended = _still_in(races, extended, config.gp.parents, config.selection.rank, bounds)
        if not extended:
            break
        for k, more in zip(extended, evaluator.evaluate(extended, [seeds[t]], experiment)):
            results[k] = races[k].evaluation = merged(results[k], more)
    return results
