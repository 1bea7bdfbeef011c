"""``dogbot replay`` as one library call.

The program is loaded with the safe loader of ``dogbot.programfile`` and turned into the same
controller evolution evaluated (``behaviour_key`` -> ``controller_for``), and
the episode runs through ``Experiment.run``, so with the stored seed a
simulator replay reproduces the stored episode fitness exactly. With a port
the body is the robot behind the parallel-port link (``--port sim``: the
virtual robot, whose pose is known, so the fitness is too; ``--port
brain-sim``: the brain board's image in the emulator, see ``dogbot.brain``;
``--port twin``: the MuJoCo twin in the maze, its own referee like the
simulator; its episode is the twin's, so it is not held to the stored fitness).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from dogbot.brain import BRAIN_MAX_COUNT, BRAIN_SIM_PORT
from dogbot.episode.runner import EpisodeResult
from dogbot.errors import DogbotError, Interrupted, UsageError
from dogbot.experiment import Experiment
from dogbot.gp.controller import behaviour_key, controller_for
from dogbot.hardware.safety import stop_report
from dogbot.interrupt import deferred_interrupts
from dogbot.programfile import load_program
from dogbot.replay.steps import Echo, EchoingController, terms_text
from dogbot.sim.simulator import MODEL_VERSION
from dogbot.validation import describe
from dogbot.viz.draw import picture_format
from dogbot.viz.episode import display_missing, show_live, write_picture
from dogbot.vocabulary import SIM, TWIN

__all__ = ["Interrupted", "ReplayOutcome", "replay"]


@dataclass
class ReplayOutcome:
    result: EpisodeResult
    fitness: float | None  # None when the body cannot know it (no tracker)
    seed: int
    stored_fitness: float | None  # the record's episode fitness, when the seed is the stored one
    picture: Path | None = None
    latched: list[int] | None = None  # the virtual board's latched words (``--port sim``)


def pace_line(sim_speed: float) -> str:
    """The virtual robot waits as the real one would (about 0.8 s a step: over a minute for 100 steps):
    say so before the user wonders, and how to go faster."""
    pace = "at the robot's pace (real time)" if sim_speed == 1 else f"at {sim_speed:g} times the robot's pace"
    return f"the virtual robot runs {pace}; --sim-speed N runs it N times faster, --sim-speed 0 without waiting"


def _experiment(config, steps: int | None, source: str, key_prefix: str, body_kind: str) -> Experiment:  # type: ignore[no-untyped-def]
    if steps is not None:
        config = config.model_copy(update={"episode": config.episode.model_copy(update={"max_steps": steps})})
    return Experiment.from_config(config, source, key_prefix, body_kind)


def replay(
    spec: str,
    *,
    port: str | None = None,
    seed: int | None = None,
    maze: str | Path | None = None,
    out: str | Path | None = None,
    steps: int | None = None,
    show: bool = False,
    sim_speed: float = 1.0,
    trace: str | Path | None = None,
    echo: Echo = print,
) -> ReplayOutcome:
    """Replay the program ``spec`` (``best.json``, ``hall_of_fame.json#N`` or a run folder),
    in its own maze or in ``maze`` (a file or a shipped maze's name)."""
    if out is not None:
        picture_format(out, extra=(".gif",))  # refused before the episode runs, not after
    loaded = load_program(spec)
    if loaded.note:
        echo(loaded.note)
    on_twin = port == TWIN
    experiment = _experiment(loaded.maze_config([maze] if maze else []), steps, loaded.file, "config.",
                             TWIN if on_twin else SIM)
    if port == BRAIN_SIM_PORT and steps is not None and experiment.limits(0).max_steps > BRAIN_MAX_COUNT:
        # The image's step counter: blame the option that set it, not the program's file. (With
        # episode.steps_per_metre the maze may bring the limit under --steps.)
        raise UsageError(f"{steps}: the brain counts up to {BRAIN_MAX_COUNT}", source="--steps")
    controller = EchoingController(controller_for(behaviour_key(loaded.tree, loaded.record["typing"])), echo)
    stored_seed = loaded.record.get("seed")
    seed = stored_seed if seed is None else seed
    if seed is None:
        raise DogbotError("the record has no stored seed; give --seed", source=loaded.source, key="seed")
    if type(seed) is not int or seed < 0:  # bool is an int to Python, not a seed
        raise DogbotError(f"expected a whole number >= 0, got {describe(seed)}; fix it or give --seed",
                          source=loaded.source, key="seed")
    why_no_window = display_missing() if show else None
    if why_no_window:
        echo(f"--show: {why_no_window}; no live window (use --out FILE.gif for an animation)")

    def start(note: str | None = None) -> None:
        where = "the MuJoCo twin" if on_twin else port or "the simulator"
        echo(f"replaying {loaded.source} on {where}, seed {seed}")
        if note:
            echo(note)
        echo(controller.header())

    latched = None
    # The twin, like the simulator, has no port to report on. Signals stay deferred until
    # stop_report has said how the session ended: a second Ctrl-C must not cut its line short.
    with deferred_interrupts(), stop_report(None if on_twin else port, echo) as bodies:
        if port is None or on_twin:
            start()
            result = experiment.run(controller, seed)  # the experiment's body, its own referee
            known = True
        elif port == BRAIN_SIM_PORT:
            from dogbot.brain.emulator import open_brain_sim
            from dogbot.brain.report import brain_image_line

            chooser, body, image = open_brain_sim(loaded.tree, loaded.record["typing"], experiment, loaded.source)
            controller = EchoingController(chooser, echo)
            bodies.append(body)
            start()
            echo(brain_image_line(image))
            result = experiment.run(controller, seed, body=body, referee=body.sim)  # the simulator knows the goal
            body.check_end(result.stop_reason)
            known = True
        else:
            from dogbot.hardware.connect import SIM_PORT, open_robot

            # Open first: a missing or busy port is one line, before any episode output.
            with open_robot(port, experiment.make_body, sim_speed=sim_speed, trace=trace, also=[BRAIN_SIM_PORT, TWIN]) as robot:
                bodies.append(robot.body)
                start(pace_line(sim_speed) if port == SIM_PORT and sim_speed > 0 else None)
                result = experiment.run(controller, seed, body=robot.body, referee=robot.referee)
                known = robot.referee is not None
                latched = robot.board.latched if robot.board is not None else None

    fitness = experiment.fitness(result) if known else None
    for line in terms_text(result, fitness if fitness is not None else math.nan, known):
        echo(line)
    # The stored fitness belongs to the simulator, the stored seed, the stored step limit and the program's own maze.
    own = loaded.record.get("maze")
    same_maze = maze is None or (isinstance(own, dict) and own.get("sha256") == experiment.maze.sha256)
    same_episode = (not on_twin and seed == stored_seed and steps in (None, loaded.config.episode.max_steps)
                    and same_maze)
    stored = loaded.record.get("episode_fitness") if same_episode else None
    if stored is not None and not _is_number(stored):
        echo(f"note: {loaded.file}: episode_fitness: not a number ({stored!r}); nothing to compare with")
        stored = None
    if stored is not None and fitness is not None:
        verdict = "reproduces" if fitness == stored else f"DIFFERS from ({fitness - stored:+.6g})"
        echo(f"{verdict} the stored episode fitness {stored!r} (seed {seed})")
    recorded = loaded.record.get("simulator_model")
    if recorded is not None and recorded != MODEL_VERSION and not on_twin:
        # Trajectories change with the model, so its episodes and fitness may too.
        echo(f"the program was evolved with simulator model {recorded}, this is model {MODEL_VERSION}")
    picture = write_picture(experiment.maze, result, out) if out and known else None
    if out and not known:
        echo(f"--out: no picture without a tracker (the path is unknown); {out} not written")
    if picture is not None:
        echo(f"wrote {picture}")
    if show and not why_no_window and known:
        show_live(experiment.maze, result)
    return ReplayOutcome(result, fitness, seed, stored, picture, latched)


def _is_number(value: object) -> bool:
    """A stored figure to compare with: a finite int or float (JSON's true is not one)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
