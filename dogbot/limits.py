"""Upper bounds on the sizes a user can ask for.

Far above anything the paper or a 2-core laptop needs, but low enough that a
typo (an extra three zeros) is refused in one line instead of eating all
memory or spinning for days. The schema (dogbot.config), the command-line
options and the seed parser all read them from here.
"""

from __future__ import annotations

MAX_POPULATION = 100_000
"""gp.population, gp.parents and gp.offspring: programs held in memory per generation."""

MAX_GENERATIONS = 100_000
"""evolution.generations (and --generations): the report keeps a column per generation."""

MAX_TRIALS = 1_000
"""evolution.trials and evolution.confirm_trials: episodes per program."""

MAX_STEPS = 100_000
"""episode.max_steps and episode.dead_repeats."""

MAX_WORKERS = 1_024
"""evaluation.workers; a local pool is further capped at the machine's cores."""

MAX_SEEDS = 10_000
"""Seeds in one sweep (--seeds): each is a run folder."""

MAX_EPISODES = 100_000_000
"""A baseline's episode budget (--episodes): days of simulation on one core."""

MAX_MAZES = 10_000
"""evolution.validation.mazes and validate --mazes: test mazes per validation."""
