"""A behaviour's record across generations (``evolution.memory``).

Every generation tests its programs on a few fresh episodes (with a maze
family, in mazes of its own), and without memory a program is ranked on
those alone: a program that reaches the goal in 99 % of episodes and one that
reaches it in 90 % both score 6 of 6 about half the time, so truncation cannot
tell them apart and keeps whichever was luckier. A strict program is a pure
function of the sensors, so a behaviour key that survives into the next
generation (as an elite copy, or bred again by another route) is the same
behaviour, and its earlier episodes are evidence about it too.

With memory, each key of the population carries its pooled record: trials,
goals and the sum of their fitness. Programs are ranked on the posterior mean
success rate under a uniform prior, (goals + 1) / (trials + 2), then on the
pooled mean fitness. The prior is what lets a long record beat a short lucky
one: 59 of 60 scores 0.968, 6 of 6 only 0.875. Only the keys of the current
population are kept (a key that drops out and comes back starts again), so the
checkpoint stays the size of the population. Records are sums in the order the
trials were run, which depends only on the seeds: the same for any number of
workers and after a resume.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import Any

from dogbot.evolve.checkpoint import RunState
from dogbot.evolve.robustness import key_from_json
from dogbot.evolve.scoring import Evaluation


@dataclass(frozen=True)
class Record:
    """Pooled trials of one behaviour: how many, how many reached the goal, their fitness sum."""

    trials: int = 0
    goals: int = 0
    fitness_sum: float = 0.0

    @classmethod
    def of(cls, evaluation: Evaluation) -> "Record":
        return cls(
            trials=len(evaluation.trials),
            goals=sum(bool(t.terms["isGoal"]) for t in evaluation.trials),
            fitness_sum=math.fsum(t.fitness for t in evaluation.trials),
        )

    def __add__(self, other: "Record") -> "Record":
        return Record(self.trials + other.trials, self.goals + other.goals, self.fitness_sum + other.fitness_sum)

    @property
    def rate(self) -> float:
        """The posterior mean success rate (uniform prior): what ranking uses."""
        return (self.goals + 1) / (self.trials + 2)

    @property
    def mean(self) -> float:
        return self.fitness_sum / self.trials if self.trials else -math.inf

    def rank_key(self, rank: str) -> tuple[float, ...]:
        """Larger is better, as ``selection.rank_key``: (rate, mean) or (mean,)."""
        return (self.rate, self.mean) if rank == "success" else (self.mean,)

    def to_json(self) -> dict[str, Any]:
        return {"trials": self.trials, "goals": self.goals, "fitness_sum": self.fitness_sum}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "Record":
        return cls(int(data["trials"]), int(data["goals"]), float(data["fitness_sum"]))


def remembered(state: RunState, keys: Sequence[Hashable]) -> dict[Hashable, Record]:
    """Each of ``keys``' record from the generations before ``state``'s (empty when new)."""
    known = {key_from_json(row["key"]): Record.from_json(row) for row in state.memory}
    return {k: known.get(k, Record()) for k in keys}
