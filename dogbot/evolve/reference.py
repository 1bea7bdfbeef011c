"""Hand-written reference programs for the shipped mazes, and the yardsticks they set.

Each shipped maze is laid out so that a small reactive program reaches the goal
on nearly every noise seed, while random programs almost never do. The robot
drifts right (FORW turns about 0.123 rad per 12 cm step, an arc of about 1 m
radius), so when nothing touches, walking forward hugs the wall on the right;
the programs turn only on contact, and one LEFT or RIGHT turns about 0.59 rad
(the twin's gait, dogbot.sim.gait):

- ``feeler_follower`` (mazes 1 and 3, and the U-turn maze 2): a right-wall follower on the feelers. A
  wall on the right feeler turns it left; a wall on the left feeler (it has
  swung across the corridor, or squared up to a wall ahead) turns it right,
  back towards the right wall; otherwise it walks on.
- ``left_on_contact`` (maze 2): any front contact turns it left.
- ``wall_follower``: the feeler follower with the left bar in place of the left
  feeler. It was mazes 1 and 3's reference until the simulator's walls had
  friction (simulator model 4): meeting a wall at an angle, the robot now
  squares up to it as the twin does, the left feeler touches before the left
  bar, and the wall follower walks on into the wall (docs/twin.md, "At a wall").
  Maze families still name it in their ``solvable`` filter.

Maze 1 and the U-turn maze 2 (``mazes/maze2-uturn.yaml``) each have a U-turn to
the right round a wall's free end with the far wall too close for the drift,
where left on contact walks back.

They ship as program files (``programs/*.json``, written by
``write_reference_programs``), so ``dogbot replay maze1-wall-follower`` and
``dogbot validate maze1-wall-follower`` run them by name.
``docs/reference-programs.md`` shows their fans. The test suite checks the
rates on a few seeds; ``benchmarks/bench_reference.py`` on the full 100 and
the random-program rates on 2000.
"""

from __future__ import annotations

import math
import random
from pathlib import Path
from typing import Any, Final

from dogbot.atomic import write_json
from dogbot.config import load_config
from dogbot.evolve.scoring import evaluate_key
from dogbot.evolve.validation import validate
from dogbot.experiment import Experiment, episode_seed
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.gp.population import random_population
from dogbot.gp.primitives import make_pset
from dogbot.gp.text import to_text
from dogbot.gp.tokens import from_tokens
from dogbot.programfile import program_record
from dogbot.resources import shipped

WALL_FOLLOWER: Final = ["IF_NOT", "SR", "IF_NOT", "TS4", "FORW", "RIGHT", "LEFT"]
FEELER_FOLLOWER: Final = ["IF_NOT", "SR", "IF_NOT", "SL", "FORW", "RIGHT", "LEFT"]
LEFT_ON_CONTACT: Final = ["IF_OR", "SL", "SR", "LEFT", "IF_NOT", "TS1", "FORW", "LEFT"]

REFERENCE_PROGRAMS: Final = {"maze1": FEELER_FOLLOWER, "maze2": LEFT_ON_CONTACT, "maze3": FEELER_FOLLOWER,
                              "maze2-uturn": FEELER_FOLLOWER}
"""Maze name -> the token list of its reference program (strict typing). The
``-uturn`` maze is maze 2 redesigned round a U-turn to the right, where left on
contact walks back."""

SHIPPED_PROGRAMS: Final = {
    "maze1-feeler-follower": ("maze1", FEELER_FOLLOWER),
    "maze3-feeler-follower": ("maze3", FEELER_FOLLOWER),
    "maze1-wall-follower": ("maze1", WALL_FOLLOWER),
    "maze2-left-on-contact": ("maze2", LEFT_ON_CONTACT),
    "maze3-wall-follower": ("maze3", WALL_FOLLOWER),
}
"""Name -> (shipped config, tokens) of the program files in the shipped ``programs/``
folder, which ``replay``, ``validate`` and ``flash-brain`` take by name. The wall
follower's files stay, so the names that the docs and earlier runs use still work."""
NAMED_PROGRAMS: Final = {"wall_follower": WALL_FOLLOWER, "feeler_follower": FEELER_FOLLOWER, "left_on_contact": LEFT_ON_CONTACT}
"""The reference programs by name, as a maze family's ``solvable`` filter names them."""

RANDOM_STREAM: Final = 3  # episode_seed stream of the random-program episodes


def program_key(tokens: list[str]):  # type: ignore[no-untyped-def]
    """The behaviour key (dogbot.gp.controller) of a strict token list."""
    return behaviour_key(_tree(tokens), "strict")


def _tree(tokens: list[str]):  # type: ignore[no-untyped-def]
    return from_tokens(list(tokens), make_pset("strict"), 17, "reference program")


def reference_record(name: str) -> dict[str, Any]:
    """The program file of the shipped program ``name`` (SHIPPED_PROGRAMS), as a run's
    best.json would hold it: scored under its shipped config on that run's
    generation-0 seeds, with its validation block. Its maze is the shipped one,
    ``../mazes/`` beside the ``programs/`` folder."""
    config_name, tokens = SHIPPED_PROGRAMS[name]
    config = load_config(shipped("configs") / f"{config_name}.yaml")
    experiment = Experiment.from_config(config)
    key = program_key(tokens)
    seeds = [episode_seed(config.seed, 0, t) for t in range(config.evolution.trials)]
    maze_file = f"../mazes/{Path(config.maze_files()[0]).name}"
    record = program_record(
        tokens=list(tokens), text=to_text(_tree(tokens)), typing="strict",
        evaluation=evaluate_key(experiment, key, seeds).to_json(), generation=0,
        config=config.with_mazes([maze_file], [experiment.maze.sha256]),
        maze_name=experiment.maze.name, maze_sha256=experiment.maze.sha256, maze_file=maze_file,
    )
    settings = config.evolution.validation
    record["validation"] = validate([experiment], key, settings.trials).to_json(settings.min_rate)
    record["origin"] = "hand-written reference program (dogbot/evolve/reference.py)"
    return record


def write_reference_programs(folder: str | Path) -> list[Path]:
    """Write every shipped program's file into ``folder`` (the source tree's ``programs/``)."""
    written = []
    for name in SHIPPED_PROGRAMS:
        path = Path(folder) / f"{name}.json"
        write_json(path, reference_record(name))
        written.append(path)
    return written


def random_program_rate(experiment: Experiment, programs: int, seed: int = 0) -> float:
    """Share of ``programs`` random programs (ramped half-and-half, 2 to 4 levels, as an
    initial population) that reach the goal in one noisy episode each."""
    return random_program_rates(experiment, programs, episodes=1, seed=seed)[0]


def random_program_rates(experiment: Experiment, programs: int, *, episodes: int = 30, min_rate: float = 0.9,
                         seed: int = 0) -> tuple[float, float]:
    """For ``programs`` random initial programs (as ``random_program_rate`` draws them): the
    share that reach the goal in their first noisy episode, and the share that reach it in
    at least ``min_rate`` of ``episodes`` (a generation-0 solver that would pass validation).
    A program's episodes stop once it can no longer reach ``min_rate``; its first episode
    is the one ``random_program_rate`` runs."""
    trees = random_population(make_pset("strict"), programs, 2, 4, random.Random(seed))
    allowed_misses = episodes - math.ceil(min_rate * episodes - 1e-9)
    first_hits = passes = 0
    for i, tree in enumerate(trees):
        controller = controller_for(behaviour_key(tree, "strict"))
        misses = 0
        for episode in range(episodes):
            goal = experiment.run(controller, episode_seed(seed, episode, i, RANDOM_STREAM), record=False).is_goal
            first_hits += goal and episode == 0
            misses += not goal
            if misses > allowed_misses:
                break
        passes += misses <= allowed_misses
    return first_hits / programs, passes / programs
