"""Group runs by config and compute the report's numbers for each group."""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from dogbot.binomial import wilson_interval
from dogbot.study.collect import RunRecord, fingerprint
from dogbot.study.stats import Effort, EpisodeEffort, cumulative_success, episode_effort, koza_effort


@dataclass
class Group:
    label: str
    runs: list[RunRecord]  # finished runs: the only ones in the numbers
    unfinished: list[RunRecord] = field(default_factory=list)

    @property
    def first(self) -> RunRecord:
        return (self.runs or self.unfinished)[0]

    @property
    def solved(self) -> list[RunRecord]:
        return [r for r in self.runs if r.solved_generation is not None]

    @property
    def validated(self) -> list[RunRecord]:
        """Finished runs whose best program carries a validation block."""
        return [r for r in self.runs if r.validation is not None]

    @property
    def not_validated(self) -> list[RunRecord]:
        return [r for r in self.runs if r.validation is None]

    @property
    def simulator_models(self) -> dict[int | None, list[RunRecord]]:
        """The group's finished runs by the simulator model they were made with (None: not recorded)."""
        models: dict[int | None, list[RunRecord]] = {}
        for run in self.runs:
            models.setdefault(run.simulator_model, []).append(run)
        return models

    @property
    def horizon(self) -> int:
        """The last generation any finished run reached (evolution: at most the budget). Per-generation
        figures stop here: past it nothing changes, and the budget alone may be huge
        (a resume with --generations 1000000000 stores it)."""
        reached = [int(r.log[-1]["generation"]) for r in self.runs if r.log]
        last = max(reached, default=0)
        # A baseline's rounds are bounded by its episode budget, not by the config's generations.
        return last if self.first.method != "gp" else min(self.first.generations, last)


@dataclass(frozen=True)
class Row:
    """One line of the table. None where a number has no meaning (no finished or solved run)."""

    config: str
    runs: int
    unfinished: int
    solved: int
    success_rate: float | None
    ci_low: float | None
    ci_high: float | None
    median_generations: float | None
    median_episodes: float | None
    effort: Effort
    median_best: float | None
    population: int
    offspring: int
    generations: int
    robust: int = 0  # runs whose best program passes validation
    validated: int = 0  # runs whose best program was validated (the others predate validation)
    median_validation_rate: float | None = None  # over the validated runs' best programs
    search: str = "GP"  # or "random search" (selection.method: random), the yardstick, or a baseline's name
    median_maze_share: float | None = None  # a maze family: the share of test mazes passed, median over runs
    episode_effort: EpisodeEffort = EpisodeEffort(math.inf, None, None)  # Koza's E in episodes, every method
    budget: int = 0  # episodes a run could spend (evolution: nominal, without stop, cache or goal trials)
    within: int | None = None  # runs solved within the report's --budget episodes (None: not asked, or not allowed them)
    ended_sooner: int | None = None  # of the others, unsolved runs that ended with fewer episodes (still failures there)

    def to_csv(self) -> dict[str, Any]:
        effort = self.effort
        return {
            "config": self.config, "runs": self.runs, "unfinished": self.unfinished, "solved": self.solved,
            "success_rate": self.success_rate, "ci95_low": self.ci_low, "ci95_high": self.ci_high,
            "median_generations_to_success": self.median_generations,
            "median_episodes_to_success": self.median_episodes,
            "effort_z99": None if math.isinf(effort.individuals) else int(effort.individuals),
            "effort_generation": effort.generation, "effort_runs": effort.runs_needed,
            "median_best_fitness": self.median_best,
            "population": self.population, "offspring": self.offspring, "generations": self.generations,
            "passes_validation": self.robust, "validated": self.validated,
            "median_validation_rate": self.median_validation_rate,
            "search": self.search, "median_test_maze_share": self.median_maze_share,
            "effort_episodes_z99": None if math.isinf(self.episode_effort.episodes) else int(self.episode_effort.episodes),
            "effort_episodes_at": self.episode_effort.at, "effort_episodes_runs": self.episode_effort.runs_needed,
            "episode_budget": self.budget, "solved_within_budget": self.within, "unsolved_ended_sooner": self.ended_sooner,
        }


def repeated_runs(records: Sequence[RunRecord]) -> tuple[list[RunRecord], list[str]]:
    """The records with each run once, and a line for each left out: a folder whose config and
    seed another folder already has (a copy) would count one run twice."""
    seen: dict[tuple[str, str, int], RunRecord] = {}
    kept, repeated = [], []
    for record in records:
        first = seen.setdefault((record.name, fingerprint(record), record.seed), record)
        if first is record:
            kept.append(record)
        else:
            repeated.append(f"{record.folder}: the same config and seed ({record.seed}) as {first.folder}")
    return kept, repeated


def group_runs(records: Sequence[RunRecord]) -> list[Group]:
    """One group per config name and settings; unlike settings under one name get labels
    that say what differs (e.g. ``maze1 [gp.offspring=1000]``)."""
    by_key: dict[tuple[str, str], list[RunRecord]] = {}
    for record in records:
        by_key.setdefault((record.name, fingerprint(record)), []).append(record)
    names = [name for name, _ in by_key]
    groups = []
    for (name, key), members in by_key.items():
        label = name
        if names.count(name) > 1:
            others = [json.loads(k) for n, k in by_key if n == name]
            label = f"{name} [{_differences(json.loads(key), others)}]"
        members.sort(key=lambda r: (r.seed, str(r.folder)))
        groups.append(Group(label, [r for r in members if r.finished], [r for r in members if not r.finished]))
    groups.sort(key=lambda g: g.label)
    return groups


def _differences(mine: dict[str, Any], all_of_them: list[dict[str, Any]]) -> str:
    flat = [_flatten(c) for c in all_of_them]
    own = _flatten(mine)
    keys = sorted(k for k in set().union(*flat) if len({json.dumps(f.get(k)) for f in flat}) > 1)
    return " ".join(f"{k}={json.dumps(own.get(k))}" for k in keys)


def _flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in data.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


BASELINE_NAMES = {"random": "random tables", "qlearning": "Q-learning", "ppo": "PPO"}


def search_name(method: str, selection: str) -> str:
    """What searched: GP, random search (evolution's ``selection.method: random``), or a baseline."""
    if method != "gp":
        return BASELINE_NAMES.get(method, method)
    return "random search" if selection == "random" else "GP"


def summarise(group: Group, z: float = 0.99, budget: int | None = None) -> Row:
    """The group's row; ``budget``: also count the runs solved within that many episodes."""
    runs, solved = group.runs, group.solved
    first = group.first
    shares = [r.validation["family"]["share"] for r in group.validated if "family" in r.validation]  # type: ignore[index, operator]
    solved_at = [r.solved_generation for r in runs]
    rate = ci = None
    if runs:
        rate = len(solved) / len(runs)
        ci = wilson_interval(len(solved), len(runs))
    return Row(
        config=group.label,
        runs=len(runs),
        unfinished=len(group.unfinished),
        solved=len(solved),
        success_rate=rate,
        ci_low=ci[0] if ci else None,
        ci_high=ci[1] if ci else None,
        median_generations=statistics.median(r.solved_generation for r in solved) if solved else None,  # type: ignore[type-var]
        median_episodes=statistics.median(r.episodes_until(r.solved_generation) for r in solved) if solved else None,  # type: ignore[arg-type]
        # Koza's E in individuals is evolution's; every method has it in episodes.
        effort=koza_effort(solved_at, group.horizon, first.population, first.offspring, z) if first.method == "gp"
        else Effort(math.inf, None, None),
        median_best=statistics.median(r.final_best for r in runs if r.log) if any(r.log for r in runs) else None,
        population=first.population,
        offspring=first.offspring,
        generations=first.generations,
        robust=sum(1 for r in group.validated if r.validation.get("passed")),  # type: ignore[union-attr]
        validated=len(group.validated),
        median_validation_rate=statistics.median(r.validation["rate"] for r in group.validated)  # type: ignore[index]
        if group.validated else None,
        search=search_name(first.method, first.config.selection.method),
        median_maze_share=statistics.median(shares) if shares else None,
        episode_effort=episode_effort([r.solved_episodes for r in runs], z),
        budget=first.episode_budget,
        **_within(runs, first.episode_budget, budget),
    )


def _within(runs: Sequence[RunRecord], allowed: int, budget: int | None) -> dict[str, int | None]:
    """Runs solved within ``budget`` episodes (a group allowed fewer has no figure). A run that
    ended unsolved is a failure there, also one that ended with fewer episodes (evolution's
    generation limit, reached sooner since cache hits cost none): leaving those out would count
    only the runs that succeeded. How many ended so is kept, for the reader."""
    if budget is None or allowed < budget:
        return {"within": None, "ended_sooner": None}
    within = sum(1 for r in runs if r.solved_episodes is not None and r.solved_episodes <= budget)
    sooner = sum(1 for r in runs if r.solved_generation is None and r.episodes < budget)
    return {"within": within, "ended_sooner": sooner}


def success_curve(group: Group) -> list[float]:
    """P(i): the share of finished runs solved by generation i, for i = 0..the budget."""
    if not group.runs:
        return []
    return cumulative_success([r.solved_generation for r in group.runs], len(group.runs), group.horizon)


def best_by_generation(group: Group) -> list[list[float]]:
    """For each generation up to the budget, every finished run's generation-best fitness.
    A run that was solved early stops; it keeps its last value (it would not have got worse
    by the goal bonus it already has), so the quartiles keep their meaning."""
    columns: list[list[float]] = [[] for _ in range(group.horizon + 1)]
    for run in group.runs:
        if not run.log:
            continue
        values = [row["best"] for row in run.log]
        for i, column in enumerate(columns):
            column.append(values[min(i, len(values) - 1)])
    return columns


@dataclass(frozen=True)
class HeldOutRow:
    """A group's held-out blocks (``dogbot validate --record``), those made like its most common one."""

    config: str
    search: str
    tested: int  # runs whose block was made that way
    passing: int  # of those, programs whose block passes (its min_rate in min_mazes of the mazes)
    passed: tuple[int, ...]  # held-out mazes passed, per tested run
    mazes: int
    test: dict[str, Any]  # how the blocks were made (dogbot.evolve.held_out.test_entry)
    untested: int  # finished runs without a block
    other_tests: int  # runs whose block was made another way, left out

    @property
    def median_passed(self) -> float:
        return statistics.median(self.passed)


def held_out_summary(group: Group) -> HeldOutRow | None:
    """The group's held-out row, or None when none of its runs has a block."""
    blocks = [r.held_out for r in group.runs if r.held_out is not None]
    if not blocks:
        return None
    # How many mazes were tested is in the figures, not the test entry: it must match too.
    tests = [json.dumps({"test": b["test"], "mazes": b["family"]["mazes"]}, sort_keys=True) for b in blocks]
    common = max(tests, key=lambda t: (tests.count(t), -tests.index(t)))  # the most common; the first of equals
    same = [b for b, t in zip(blocks, tests) if t == common]
    first = group.first
    return HeldOutRow(
        config=group.label,
        search=search_name(first.method, first.config.selection.method),
        tested=len(same),
        passing=sum(1 for b in same if b.get("passed")),
        passed=tuple(b["family"]["passed"] for b in same),
        mazes=same[0]["family"]["mazes"],
        test=same[0]["test"],
        untested=len(group.runs) - len(blocks),
        other_tests=len(blocks) - len(same),
    )
