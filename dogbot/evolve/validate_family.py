"""``dogbot validate BEST --family CONFIG``: a program in a maze family's unseen test mazes.

The test mazes, the episode limits and ``evolution.validation`` (trials per
maze, ``mazes``, ``min_rate``, ``min_mazes``) come from CONFIG; the robot (its
gait) and everything else from the program's own record. A program evolved on
a family is validated in its own family's test mazes without ``--family``.
Each maze gets the same fresh validation seeds (dogbot.evolve.validation), so
the figures are the same for any number of workers.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from dogbot.binomial import wilson_interval
from dogbot.config import ExperimentConfig, load_config
from dogbot.errors import ConfigError
from dogbot.evolve.validation import Counts, ValidationResult
from dogbot.maze.family import MazeFamily
from dogbot.resources import resolve_config

PER_MAZE_ROWS = 10  # up to this many test mazes, each gets its own line


def family_config(record_config: ExperimentConfig, family_file: str | None) -> ExperimentConfig:
    """The record's config in the family's test setting: maze, episode and validation from
    ``family_file`` (a path or a shipped config's name), or from the record's own family."""
    if family_file is None:
        assert record_config.family is not None
        return record_config.with_drawn([])
    path = resolve_config(family_file)
    source = load_config(path)
    if source.family is None:
        raise ConfigError("not a maze family config (its maze: names files)", source=path, key="maze")
    trained = record_config.family
    if trained is not None and _same_mazes(trained, source.family):
        (first, last), (low, high) = source.family.test, trained.train
        if first <= high and low <= last:
            raise ConfigError(f"test seeds {first}-{last} overlap the seeds {low}-{high} the program was trained on "
                              "(the same generator, so the same mazes): they are not unseen", source=path, key="maze.test")
        # A smaller share's test layouts are some of the larger's (a layout is a test one when its hash is below
        # the share), so they are still unseen; a larger share, or the seed split, may hold trained layouts.
        share, trained_share = source.family.test_share, trained.test_share
        if share is None or trained_share is None or share > trained_share:
            def named(value: float | None) -> str:
                return "the seed split" if value is None else f"{value:g}"
            raise ConfigError(f"{named(share)} splits the layouts otherwise than the {named(trained_share)} the program "
                              "was trained with: some of these test layouts may be ones it trained on",
                              source=path, key="maze.test_share")
    evolution = record_config.evolution.model_copy(update={"validation": source.evolution.validation})
    return record_config.model_copy(update={"maze": source.maze.model_copy(update={"drawn": []}),
                                            "maze_sha256": None, "episode": source.episode, "evolution": evolution})


def _same_mazes(a: MazeFamily, b: MazeFamily) -> bool:
    """Whether one seed gives the same maze in both families (their geometry agrees)."""
    return (a.cell, a.fillet, a.goal_radius) == (b.cell, b.fillet, b.goal_radius)


def _share(successes: int, trials: int) -> tuple[str, str]:
    low, high = wilson_interval(successes, trials)
    return f"{successes}/{trials}", f"({successes / trials:.0%}, 95 % CI {low:.0%}–{high:.0%})"


def family_lines(result: ValidationResult, min_rate: float, min_mazes: float, row: Callable[[str, Counts], str]) -> list[str]:
    """Per maze (a few), then: mazes passed, the mean and the worst, and the verdict."""
    lines = [row(m.name, m) for m in result.mazes] if len(result.mazes) <= PER_MAZE_ROWS else []
    summary: dict[str, Any] = result.family_json(min_rate, min_mazes)
    worst = result.worst()
    mazes, maze_rate = _share(summary["passed"], summary["mazes"])
    episodes, episode_rate = _share(result.successes, result.trials)
    low, high = worst.interval
    lines += [
        f"passes in {mazes} test mazes {maze_rate}: at least {min_rate:.0%} of its {worst.trials} fresh episodes in each",
        f"mean rate over the mazes {summary['mean_rate']:.0%}; all episodes {episodes} {episode_rate}",
        f"worst maze {worst.name}: {worst.successes}/{worst.trials} ({worst.rate:.0%}, 95 % CI {low:.0%}–{high:.0%})",
        f"{'passes' if result.passes(min_rate, min_mazes) else 'fails'} validation (at least {min_mazes:.0%} "
        f"of the test mazes; seed {result.seed}, stream {result.stream})",
    ]
    return lines


def same_as_record(stored: dict[str, Any] | None, result: ValidationResult, min_rate: float) -> str | None:
    """"reproduces" or "DIFFERS from" the record's block, when it was made the same way."""
    family = (stored or {}).get("family")
    if stored is None or family is None or stored.get("seed") != result.seed:
        return None
    if family.get("mazes") != len(result.mazes) or stored.get("trials") != result.trials:
        return None
    same = family.get("passed") == result.passed_mazes(min_rate) and stored.get("successes") == result.successes
    return (("reproduces" if same else "DIFFERS from") +
            f" the record's validation ({family.get('passed')}/{family.get('mazes')} test mazes)")
